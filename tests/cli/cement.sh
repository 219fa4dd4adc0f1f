#!/usr/bin/env bash
# cement's command line (DESIGN.md §6) on the paper-sized test packing of tests/pd
# (test_cement_packing.hpp; made by test_pd once per build tree): --help lists the options
# with defaults and units; a sample larger than the packing and a cement fraction above the
# void fraction → exit status 1 with a message naming the problem, no output left behind;
# bad usage → 2; a small bonds sample, a filled one (--fill-voids) and a `none` sample →
# sample.h5 that h5dump reads.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/cement"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
packing="$(test_packing)" || exit 1


"$bin" --help >help.txt 2>&1 || fail "cement --help exited $?"
for opt in --scheme --cement-fraction --diameter --height --no-truncate --bond-gap --spacing \
           --platen-thickness --platens --seed --cement-method --threads --clogs --band-width; do
  grep -q -- "$opt" help.txt || fail "--help lacks $opt"
done
grep -q "0.15" help.txt || fail "--help lacks the default cement fraction 0.15"
grep -q "\[m\]" help.txt || fail "--help names no unit [m]"

expect 1 "sample height 0.5 m exceeds the packing's" -- "$packing" --scheme bonds --height 0.5
expect 1 "exceeds the void fraction" -- "$packing" --scheme clogs --cement-fraction 0.8 --height 0.04
expect 1 "bonds reach at most" -- "$packing" --scheme bonds --cement-fraction 0.4 --height 0.04
expect 2 "" -- "$packing" --scheme glue
expect 1 "missing.h5: no such file" -- missing.h5 --scheme bonds
# Invalid lengths are refused whatever the scheme; so are options the scheme ignores.
expect 1 "positive length" -- "$packing" --scheme none --diameter -0.05 --height 0
expect 1 "did you mean 0.05 " -- "$packing" --scheme bonds --diameter 50
expect 1 "--diameter has no effect with --scheme none" -- "$packing" --scheme none --diameter 0.05
expect 1 "--cement-fraction has no effect with --scheme none" -- "$packing" --scheme none --cement-fraction 0.1
expect 1 "--band-width has no effect with --scheme bonds" -- "$packing" --scheme bonds --band-width 0.004
expect 1 "--clogs has no effect with --scheme bonds" -- "$packing" --scheme bonds --clogs 5
expect 1 "--height has no effect with --no-truncate" -- "$packing" --scheme bonds --no-truncate --height 0.04

"$bin" "$packing" -o s.h5 --scheme bonds --cement-fraction 0.05 --height 0.04 --spacing 0.005 \
  --platens rigid --threads 2 2>run.txt || fail "cement --scheme bonds exited $? ($(cat run.txt))"
# The 5 % within ±0.5 % absolute (the issue's tolerance, as CementSample's checks).
made="$(sed -n 's/.*fractions: cement \([0-9.]*\).*/\1/p' run.txt)"
awk -v f="$made" 'BEGIN { exit !(f != "" && f - 0.05 <= 0.005 && 0.05 - f <= 0.005) }' ||
  fail "cement did not report the 5 % it made: $(cat run.txt)"
grep -q "rock [0-9.]*, void" run.txt || fail "cement did not report the sample's rock fraction: $(cat run.txt)"
# Every void filled (--fill-voids, scheme 1's 50 %): the cement is 1 - the rock fraction, no
# void is left, the target 0.5 names the paper's point; bond options do nothing there.
expect 1 "--bond-gap has no effect with --fill-voids" -- "$packing" --scheme bonds --fill-voids --bond-gap 0.001
expect 1 "--fill-voids has no effect with --scheme clogs" -- "$packing" --scheme clogs --fill-voids
"$bin" "$packing" -o f.h5 --scheme bonds --fill-voids --height 0.04 --spacing 0.005 --platens rigid --threads 2 \
  2>fill.txt || fail "cement --fill-voids exited $? ($(cat fill.txt))"
line="$(grep 'fractions: cement' fill.txt)"
awk -v l="$line" 'BEGIN {
  if (!match(l, /cement [0-9.]+ \(target [0-9.]+/)) exit 1
  n = split(substr(l, RSTART, RLENGTH), w, /[ (]+/); c = w[2]; t = w[4]
  match(l, /rock [0-9.]+, void [-0-9.]+/); split(substr(l, RSTART, RLENGTH), v, /[ ,]+/)
  exit !(t == 0.5 && v[4] + 0 == 0 && c + v[2] > 0.9998 && c + v[2] < 1.0002 && c > 0.4)
}' || fail "cement --fill-voids did not report cement = 1 - rock, void 0, target 0.5: $line"
grep -q "every void filled" fill.txt || fail "cement --fill-voids did not say it filled the voids: $(cat fill.txt)"
"$bin" "$packing" -o n.h5 --scheme none -q || fail "cement --scheme none exited $?"
if command -v h5dump >/dev/null; then
  grep -q '"sample"' <(h5dump -a /stage s.h5) || fail "s.h5 stage is not sample"
  grep -q '"bonds"' <(h5dump -a /sample/scheme s.h5) || fail "s.h5 /sample/scheme is not bonds"
  grep -q "cement#1" <(h5dump -d /bodies/name s.h5) || fail "s.h5 has no cement body"
  grep -q '"none"' <(h5dump -a /sample/scheme n.h5) || fail "n.h5 /sample/scheme is not none"
  grep -q '"bonds"' <(h5dump -a /sample/scheme f.h5) || fail "f.h5 /sample/scheme is not bonds"
  grep -q '(0): 0.5$' <(h5dump -a /sample/target_cement_fraction f.h5) || fail "f.h5 target is not 0.5"
  grep -q '(0): 0$' <(h5dump -a /sample/void_fraction f.h5) || fail "f.h5 /sample/void_fraction is not 0"
fi

[ "$failures" -eq 0 ] && echo "cement CLI: all checks passed"
exit "$failures"
