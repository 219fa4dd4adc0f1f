#!/usr/bin/env bash
# pack's command line (DESIGN.md §6, issue "pack"): --help lists the options with defaults and
# units; a mould narrower than the largest particle, zero particles and a file that is not a
# particles file → exit status 1 with a message naming the problem, no output left behind;
# bad usage → 2; a short drop of 6 rockgen rocks → packing.h5 of stage packing with /packing.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pack"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"

"$bindir/rockgen" -n 3 --size 0.014:0.020 --seed 1 -o rocks -q || { echo "FAIL: rockgen"; exit 1; }
"$bindir/mesh2points" rocks/*.stl --method lattice --spacing 0.003 -o particles.h5 -q ||
  { echo "FAIL: mesh2points"; exit 1; }
echo "not an HDF5 file" > text.h5


"$bin" --help >help.txt 2>&1 || fail "pack --help exited $?"
for opt in --count --mould-diameter --model --friction --body-force --seed --scale-range --threads \
           --contact-stiffness --damping --max-time --quiet; do
  grep -q -- "$opt" help.txt || fail "--help lacks $opt"
done
grep -q "=70" help.txt || fail "--help lacks the default count 70"
grep -q "\[m\]" help.txt || fail "--help names no unit [m]"

expect 1 "narrower than particle" -- particles.h5 --mould-diameter 0.012
expect 1 "count 0" -- particles.h5 --count 0
expect 1 "text.h5" -- text.h5
"$bin" particles.h5 -o p.h5 --count 6 --max-time 0.05 -q 2>run.txt || fail "pack exited $? ($(cat run.txt))"
expect 1 "stage is 'packing'" -- p.h5
expect 2 "" -- particles.h5 --model soft
expect 1 "missing.h5: no such file" -- missing.h5
expect 1 "did you mean 0.05 " -- particles.h5 --mould-diameter 50
expect 1 "positive length" -- particles.h5 --skin -0.001
grep -q "particle friction" help.txt || fail "--help does not say --friction is the particle friction"
expect 1 "scale-range" -- particles.h5 --scale-range 1.1

if command -v h5dump >/dev/null; then
  grep -q '"packing"' <(h5dump -a /stage p.h5) || fail "p.h5 stage is not packing"
  for d in rotation translation contact_force history; do
    h5dump -H -d /packing/$d p.h5 >/dev/null 2>&1 || fail "p.h5 lacks /packing/$d"
  done
  h5dump -a /packing/rock_fraction p.h5 >/dev/null 2>&1 || h5dump -d /packing/rock_fraction p.h5 >/dev/null 2>&1 ||
    fail "p.h5 lacks /packing/rock_fraction"
fi

[ "$failures" -eq 0 ] && echo "pack CLI: all checks passed"
exit "$failures"
