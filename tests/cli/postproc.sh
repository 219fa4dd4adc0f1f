#!/usr/bin/env bash
# postproc's command line on a small campaign (issue 19): two schemes × two cement fractions ×
# two seeds of synthetic results (tests/support/synthetic_campaign.cpp: the schema as pdsolve
# writes it, made-up curves and damage bands). The report holds every table and figure —
# campaign.csv with a row per sweep point, the per-scheme stress–strain curves and damage
# sheets as PNGs — and with --paper-check a verdict line per claim of the paper, printed also
# with --quiet; without it no paper_check.txt. Bad usage → 2, a missing result → 1.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/postproc"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"

"$bindir/../tests/synthetic_campaign" results 2 bonds/0.1 bonds/0.2 clogs/0.1 clogs/0.2 ||
  { echo "FAIL: synthetic_campaign exited $?"; exit 1; }
"$bin" --help > help.txt 2>&1 || fail "postproc --help exited $?"
grep -q -- "--paper-check" help.txt || fail "--help lacks --paper-check"

"$bin" results/samples/*/*/seed*/result.h5 -o report --paper-check -q > out.txt 2> err.txt ||
  fail "postproc --paper-check exited $?: $(tail -3 err.txt)"

# is_png FILE: a non-empty PNG (its 8-byte signature) of more than 10 kB (axes and text alone
# take that much).
is_png() {
  [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
    [ "$(stat -c %s "$1")" -gt 10000 ]
}
for png in stress_strain ucs_vs_cement modulus_vs_cement stress_strain_bonds stress_strain_clogs \
           damage_bonds damage_clogs; do
  is_png "report/$png.png" || fail "report/$png.png is missing or not a PNG"
  [ -s "report/$png.gp" ] || fail "no script report/$png.gp"
done
[ -s report/damage_bonds.raw ] || fail "no pictures report/damage_bonds.raw"
# The sheet shows a column per fraction, each of its first seed, 4 pictures a column.
grep -q '"φ = 10 %\\nseed 1"' report/damage_bonds.gp && grep -q '"φ = 20 %\\nseed 1"' report/damage_bonds.gp &&
  ! grep -q 'seed 2' report/damage_bonds.gp || fail "damage_bonds.gp does not show the first seed of each fraction"
[ "$(grep -c 'with image' report/damage_bonds.gp)" = 8 ] || fail "damage_bonds.gp does not draw 2 × 4 pictures"

# campaign.csv: a row per sweep point, n = 2 seeds, the paper's columns.
[ -f report/campaign.csv ] || fail "no report/campaign.csv"
head -1 report/campaign.csv | grep -q "^scheme,cement_fraction,n,ucs_mean_pa,ucs_std_pa,youngs_modulus_mean_pa,youngs_modulus_std_pa,youngs_modulus_extensometer_mean_pa" ||
  fail "campaign.csv header: $(head -1 report/campaign.csv)"
rows="$(tail -n +2 report/campaign.csv | cut -d, -f1-3 | tr '\n' ' ')"
[ "$rows" = "bonds,0.1,2 bonds,0.2,2 clogs,0.1,2 clogs,0.2,2 " ] || fail "campaign.csv rows: $rows"

# paper_check.txt: 13 verdict lines, the same as printed (with --quiet).
claims="$(grep -cv '^#' report/paper_check.txt 2>/dev/null)"
[ "$claims" = 13 ] || fail "paper_check.txt has ${claims:-no} claim lines, expected 13"
bad="$(grep -v '^#' report/paper_check.txt | grep -Ev ': (HOLDS|DOES NOT HOLD|CANNOT TELL) — ')"
[ -z "$bad" ] || fail "claim lines without a verdict: $bad"
[ "$(grep -c '^paper check: ' out.txt)" = 13 ] || fail "--quiet --paper-check printed: $(cat out.txt)"
grep -q "^paper check: scheme 3's slope jumps beyond 36.5 % (stage FC), UCS: CANNOT TELL" out.txt ||
  fail "no CANNOT TELL for scheme 3, which the campaign lacks: $(grep 'scheme 3' out.txt)"

"$bin" results/samples/bonds/*/seed*/result.h5 -o plain -q --no-plots > /dev/null 2>&1 ||
  fail "postproc without --paper-check exited $?"
[ -f plain/campaign.csv ] && [ ! -e plain/paper_check.txt ] ||
  fail "without --paper-check: campaign.csv and no paper_check.txt expected: $(ls plain)"

"$bin" missing.h5 -o bad > /dev/null 2> err.txt
rc=$?
[ "$rc" -eq 1 ] && grep -q "missing.h5" err.txt || fail "a missing result: exit $rc, $(cat err.txt)"
"$bin" results/samples/bonds/0.1/seed1/result.h5 -o bad --paper-check=maybe > /dev/null 2> err.txt
rc=$?
[ "$rc" -eq 2 ] || fail "--paper-check=maybe: exit $rc, expected 2 (bad usage): $(cat err.txt)"

[ "$failures" -eq 0 ] && echo "postproc CLI: all checks passed"
exit "$failures"
