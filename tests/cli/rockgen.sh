#!/usr/bin/env bash
# rockgen's command line (DESIGN.md §6): files written, determinism, exit status 0/1/2 and
# messages, nothing left behind on bad input. Needs PDCGM_BIN (set by ctest); uses the NIST
# data for --from-sh when PDCGM_NIST_DIR holds them.
set -u
bin="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)/rockgen"
[ -x "$bin" ] || { echo "FAIL: $bin not built"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect STATUS NEEDLE -- ARGS...: run rockgen, check the exit status and that stderr names the problem.
expect() {
  local status="$1" needle="$2"
  shift 3
  "$bin" "$@" >out.txt 2>err.txt
  local rc=$?
  [ "$rc" -eq "$status" ] || fail "rockgen $* exited $rc, expected $status ($(cat err.txt))"
  grep -q -- "$needle" err.txt || fail "rockgen $*: stderr lacks '$needle': $(cat err.txt)"
}

# --help lists every option with its default and unit.
"$bin" --help >help.txt || fail "--help exited $?"
for opt in -o,--output -n,--count "--size TEXT=0.014:0.020" "--seed UINT=1" "--level INT=4" --from-sh \
  "--max-degree INT=-1" "--unit TEXT:{mm,m}=mm" --threads --quiet --config "\[m\]"; do
  grep -q -- "$opt" help.txt || fail "--help lacks '$opt'"
done

# Generation: 5 rocks, binary STL of 5,120 faces each (84 + 50·5120 bytes), rocks.csv with a
# header and one row per rock whose ESDs lie in the range.
"$bin" -n 5 --size 0.014:0.020 --seed 1 -o a -q || fail "generation exited $?"
[ "$(ls a | wc -l)" -eq 6 ] || fail "expected 5 STL + rocks.csv, found: $(ls a)"
for i in 1 2 3 4 5; do
  f="a/rock-000$i.stl"
  [ -f "$f" ] || { fail "$f missing"; continue; }
  [ "$(stat -c %s "$f")" -eq 256084 ] || fail "$f has $(stat -c %s "$f") bytes, expected 256084"
done
[ "$(wc -l <a/rocks.csv)" -eq 6 ] || fail "rocks.csv: $(wc -l <a/rocks.csv) lines"
head -1 a/rocks.csv | grep -q '^file,esd_m,length_m,width_m,thickness_m,volume_m3' || fail "rocks.csv header: $(head -1 a/rocks.csv)"
awk -F, 'NR > 1 && ($2 < 0.014 * (1 - 1e-9) || $2 > 0.020 * (1 + 1e-9)) {bad++} END {exit bad > 0}' a/rocks.csv ||
  fail "an ESD outside 0.014:0.020 in rocks.csv"
ls a | grep -q '\.tmp$' && fail "temporary files left in a/"

# Same seed → same bytes, whatever the thread count; another seed → other rocks.
"$bin" -n 5 --seed 1 -o b -q --threads 1 || fail "rerun exited $?"
"$bin" -n 5 --seed 1 -o c -q --threads 2 || fail "rerun exited $?"
for f in rock-0001.stl rock-0005.stl rocks.csv; do
  cmp -s "a/$f" "b/$f" || fail "$f differs between two runs with seed 1"
  cmp -s "a/$f" "c/$f" || fail "$f differs between 1 and 2 threads"
done
"$bin" -n 2 --seed 2 -o d -q || fail "seed 2 exited $?"
cmp -s a/rock-0001.stl d/rock-0001.stl && fail "seeds 1 and 2 gave the same rock"
# The first k rocks of n are the k rocks of n = k, and a smaller rerun into the same folder
# leaves no stale rocks behind.
"$bin" -n 3 --seed 1 -o a -q || fail "rerun -n 3 exited $?"
[ "$(ls a | wc -l)" -eq 4 ] || fail "after -n 3 into a/: $(ls a)"
cmp -s a/rock-0003.stl b/rock-0003.stl || fail "rock 3 of -n 3 differs from rock 3 of -n 5"

# --config reads the same options (the command line wins).
printf 'count = 2\nseed = 1\nsize = "0.014:0.020"\n' >opts.toml
"$bin" --config opts.toml -o e -q || fail "--config exited $?"
[ "$(ls e | wc -l)" -eq 3 ] && cmp -s e/rock-0002.stl b/rock-0002.stl || fail "--config run differs"

# Bad input: exit 1, a message naming the problem and the fix, and no output.
expect 1 "at least 1" -- -n 0 -o bad
expect 1 "at least 1" -- -n -4 -o bad
expect 1 "MIN is larger than MAX" -- --size 0.02:0.01 -o bad
expect 1 "must be positive" -- --size -0.01:0.02 -o bad
expect 1 "must be positive" -- --size 0:0.02 -o bad
expect 1 "MIN:MAX" -- --size "" -o bad
expect 1 "not a number" -- --size 0.01:abc -o bad
expect 1 "level" -- --level 12 -o bad
# Lengths are metres: mm typed where m are meant is refused with the unit spelled out.
expect 1 "14–20 m rocks.*did you mean 0.014:0.02" -- --size 14:20 -o bad
expect 1 "did you mean 0.05:0.1" -- --cylinder 50:100 -o bad.stl
expect 1 "did you mean 0.01 " -- --sphere 10 -o bad.stl
expect 1 "positive length" -- --sphere 0 -o bad.stl
[ -e bad ] && fail "bad input left 'bad' behind"
touch plainfile
expect 1 "not a folder" -- -n 1 -o plainfile

# Bad usage: exit 2.
expect 2 "" -- --no-such-option -o bad
expect 2 "" -- -n abc -o bad
expect 2 "" -- -n 5
expect 2 "excludes" -- --from-sh x.dat -n 3 -o x.stl
expect 2 "" -- --from-sh x.dat --unit inch -o x.stl
expect 2 "" -- --max-degree 3 -o bad

# --from-sh: a sphere (a_00 only) in mm → metres; malformed files → exit 1 naming the line.
printf '%4d%4d%20.10f%20.10f\n' 0 0 35.4490770181 0 1 1 0 0 1 0 0 0 1 -1 0 0 >sphere.dat
"$bin" --from-sh sphere.dat -o sphere.stl -q || fail "--from-sh sphere exited $?"
[ "$(stat -c %s sphere.stl 2>/dev/null)" = 256084 ] || fail "sphere.stl size"
# 35.449077/sqrt(4π) = 10 mm → the first vertex lies at 0.010 m: float32 bytes of its x, y, z.
od -A n -t f4 -j 96 -N 12 sphere.stl | awk '{r = sqrt($1*$1 + $2*$2 + $3*$3); exit !(r > 0.0099999 && r < 0.0100001)}' ||
  fail "sphere vertex radius is not 0.010 m: $(od -A n -t f4 -j 96 -N 12 sphere.stl)"
expect 1 "cannot open" -- --from-sh missing.dat -o m.stl
printf '%4d%4d%20.10f%20.10f\n' 0 0 35.4 0 1 1 0 0 1 0 0 0 >short.dat
expect 1 "incomplete" -- --from-sh short.dat -o m.stl
printf '%4d%4d%20.10f%20.10f\n' 0 0 35.4 0 1 0 0 0 1 1 0 0 1 -1 0 0 >order.dat
expect 1 "line 2" -- --from-sh order.dat -o m.stl
printf '%4d%4d%20.10f%20.10f\n' 0 0 1 0 1 1 0 0 1 0 5 0 1 -1 0 0 >spiky.dat
expect 1 "not star-shaped" -- --from-sh spiky.dat -o m.stl
expect 1 "holds degrees 0..1" -- --from-sh spiky.dat --max-degree 4 -o m.stl
[ -e m.stl ] && fail "a failed --from-sh left m.stl behind"
ls | grep -q '\.tmp$' && fail "temporary files left behind"

# A NIST particle: with --unit m the vertices are those of the shipped STL (made from the same
# file at level 4) byte for byte; only the header and the facet normals' last bits differ.
nist="${PDCGM_NIST_DIR:-}"
if [ -n "$nist" ] && [ -f "$nist/dat/MA111-7-coarse-anm-00002.dat" ]; then
  "$bin" --from-sh "$nist/dat/MA111-7-coarse-anm-00002.dat" --unit m -o p2.stl -q || fail "--from-sh NIST exited $?"
  differing=$(cmp -l p2.stl "$nist/stl/MA111-7-coarse-anm-00002.stl" |
    awk '{o = $1 - 1 - 84; if (o >= 0 && (o % 50) >= 12 && (o % 50) < 48) v++} END {print v + 0}')
  [ "$differing" -eq 0 ] || fail "$differing vertex bytes differ from the shipped NIST STL"
  "$bin" --from-sh "$nist/dat/MA111-7-coarse-anm-00002.dat" --max-degree 28 -o p2mm.stl 2>err.txt || fail "--from-sh mm exited $?"
  grep -q "ESD 16.0" err.txt || fail "--from-sh summary: $(cat err.txt)"
else
  echo "NIST data absent: --from-sh comparison with the shipped STL skipped"
fi

[ "$failures" -eq 0 ] && echo "rockgen CLI: all checks passed"
exit $((failures > 0))
