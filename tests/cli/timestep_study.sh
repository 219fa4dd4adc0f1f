#!/usr/bin/env bash
# pipelines/timestep_study.sh on made-up quick-sweep reports with known answers: the paired
# change of each sample against the reference variant, their mean and sample std per sample
# kind, the steps against the first variant, and named errors for a missing report or a
# reference that is not among the variants.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"
d="$work/timestep"
# variant NAME STEPS UCS1 UCS2 [MPa]: clogs 26.5 % seeds 1 and 2, E 10 GPa, 10 ms per step.
variant() {
  local r="$d/$1/quick-sweep/report" steps="$2"
  mkdir -p "$r"
  echo "file,scheme,cement_fraction,ucs_pa,youngs_modulus_pa,strain_at_peak,points,steps,loop_wall_time_s" > "$r/summary.csv"
  shift 2
  local k=0 u
  for u in "$@"; do
    k=$((k + 1))
    echo "../../samples/clogs/0.265/seed$k/result.h5,clogs,0.265,${u}e6,10e9,0.002,5000,$steps,$((steps / 100))" >> "$r/summary.csv"
  done
}
variant big 1000 9 12      # against small: −10 % and +20 %: mean +5 %, sample std 21.21 %
variant small 2000 10 10
"$root/pipelines/timestep_study.sh" "$d" small big small > "$work/log" 2>&1 ||
  fail "timestep_study.sh failed: $(tail -3 "$work/log")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { r[$c["sample"] "/" $c["variant"]] = $c["ucs_change"] " " $c["youngs_modulus_change"] " " $c["steps"] }
  END { exit !(r["clogs/0.265/seed1/big"] == "-0.1000 0.0000 1000" && r["clogs/0.265/seed2/big"] == "0.2000 0.0000 1000" &&
               r["clogs/0.265/seed1/small"] == "0.0000 0.0000 2000" && NR == 5) }' "$d/timestep.csv" ||
  fail "timestep.csv: $(cat "$d/timestep.csv")"
grep -Eq "^clogs/0.265 +big +2 +10.500 ± 2.121 +\+5.00 ± 21.21 +% +\+0.00 ± 0.00 +% +1.00$" "$d/timestep.txt" ||
  fail "timestep.txt, big: $(cat "$d/timestep.txt")"
grep -Eq "^clogs/0.265 +small +2 +10.000 ± 0.000 +\+0.00 ± 0.00 +% +\+0.00 ± 0.00 +% +2.00$" "$d/timestep.txt" ||
  fail "timestep.txt, small: $(cat "$d/timestep.txt")"
# A missing variant's report and a reference outside the variants are named; nothing is written.
rm -f "$d/timestep.csv" "$d/timestep.txt"
"$root/pipelines/timestep_study.sh" "$d" big big tiny > "$work/missing.log" 2>&1 && fail "a missing variant was accepted"
grep -q "tiny/quick-sweep/report/summary.csv is missing" "$work/missing.log" || fail "missing: $(cat "$work/missing.log")"
"$root/pipelines/timestep_study.sh" "$d" tiny big small > "$work/ref.log" 2>&1 && fail "a reference outside the variants was accepted"
grep -q "the reference tiny is not among the variants" "$work/ref.log" || fail "reference: $(cat "$work/ref.log")"
[ ! -e "$d/timestep.csv" ] && [ ! -e "$d/timestep.txt" ] || fail "a failed gather left timestep.csv or timestep.txt"
[ "$failures" -eq 0 ] && echo "timestep study: all checks passed"
exit "$failures"
