#!/usr/bin/env bash
# pipelines/convergence.sh on made-up quick-sweep reports with known answers: the mean and
# sample std per spacing, the change against the finest spacing, the coarsest spacing from
# which all finer ones are within 5 %, and the plot.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"
d="$work/convergence"
# sweep H UCS1 UCS2 UCS3 [MPa]: bonds 15 % with E 10 GPa (platen) and 8 GPa (extensometer).
sweep() {
  local s="$d/h$1/quick-sweep"
  mkdir -p "$s/report"
  printf '%s\n%s\n' spacing_m,horizon_m,cement_sc,cement_ucs_pa,cement_youngs_modulus_pa,rock_sc,rock_ucs_pa,rock_youngs_modulus_pa \
    "$1,$2,1.2e-3,85e6,21e9,7.9e-4,150e6,59e9" > "$s/calibration.csv"
  echo "file,scheme,cement_fraction,ucs_pa,youngs_modulus_pa,strain_at_peak,youngs_modulus_extensometer_pa,points,loop_wall_time_s" > "$s/report/summary.csv"
  # points ∝ h⁻³ (1000 at 4 mm), loop wall time 10 ms per point
  local pts
  pts="$(awk -v h="$1" 'BEGIN { printf "%d", 1000 * (0.004 / h) ^ 3 }')"
  shift 2
  for u in "$@"; do echo "r.h5,bonds,0.15,${u}e6,10e9,0.002,8e9,$pts,$((pts / 100))" >> "$s/report/summary.csv"; done
}
sweep 0.004 0.012 9 10 11    # mean 10, std 1: 22 % below the finest
sweep 0.002 0.006 12 12.4 12.8  # mean 12.4: 3.1 % below
sweep 0.001 0.003 12.8
"$root/pipelines/convergence.sh" "$d" 0.004 0.002 0.001 > "$work/log" 2>&1 ||
  fail "convergence.sh failed: $(tail -3 "$work/log")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  $1 == "0.004" { if ($c["n"] != 3 || $c["ucs_mean_pa"] != 1e7 || $c["ucs_std_pa"] != 1e6 ||
                      $c["ucs_change"] != "-0.2188" || $c["youngs_modulus_change"] != "0.0000") bad = 1; ++m }
  $1 == "0.002" { if ($c["ucs_change"] != "-0.0312" || $c["youngs_modulus_extensometer_mean_pa"] != 8e9) bad = 1; ++m }
  $1 == "0.001" { if ($c["n"] != 1 || $c["ucs_std_pa"] != 0 || $c["ucs_change"] != "0.0000") bad = 1; ++m }
  END { exit bad || m != 3 }' "$d/convergence.csv" || fail "convergence.csv: $(cat "$d/convergence.csv")"
# The same seed (1: 9 → 12 → 12.8) is 6.25 % off at 0.002; the means (10 → 12.4 → 12.8) 3.1 %.
grep -Eq "bonds 15 % +none coarser than the finest \(seed 1\) +0.002 m" "$d/convergence.txt" ||
  fail "convergence.txt: $(cat "$d/convergence.txt")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { p[$1] = $c["ucs_paired_change"]; s[$1] = $c["paired_seed"] }
  END { exit !(p["0.004"] == "-0.2969" && p["0.002"] == "-0.0625" && p["0.001"] == "0.0000" && s["0.004"] == 1) }' \
  "$d/convergence.csv" || fail "paired changes: $(cat "$d/convergence.csv")"
grep -Eq "h 0.001 +m +64000 points +640.0 s" "$d/convergence.txt" || fail "cost in convergence.txt: $(cat "$d/convergence.txt")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next } $1 == "0.002" && ($c["points_mean"] != 8000 || $c["loop_wall_time_mean_s"] != 80) { bad = 1 }
  END { exit bad }' "$d/convergence.csv" || fail "cost in convergence.csv: $(cat "$d/convergence.csv")"
[ "$(($(wc -l < "$d/convergence_calibration.csv") - 1))" -eq 3 ] || fail "convergence_calibration.csv has not 3 rows"
if command -v gnuplot > /dev/null; then [ -s "$d/convergence.png" ] || fail "no convergence.png"; fi
# A missing spacing is named.
"$root/pipelines/convergence.sh" "$d" 0.004 0.0005 > "$work/missing.log" 2>&1 && fail "a missing spacing was accepted"
grep -q "h0.0005/quick-sweep/report/summary.csv is missing" "$work/missing.log" || fail "missing: $(cat "$work/missing.log")"
[ "$failures" -eq 0 ] && echo "convergence: all checks passed"
exit "$failures"
