#!/usr/bin/env bash
# Strain-rate study (DESIGN.md §3.5): one sample loaded at several strain rates; reports how
# much UCS and E change against the slowest rate, so that a sweep may use a faster rate when
# its UCS is within 2 % of the slow one.
#
# usage: rate_study.sh SAMPLE.h5 OUTDIR RATE...   (fastest first is cheapest to stop early)
# writes OUTDIR/rate-R.h5 per rate, OUTDIR/report/ (postproc) and OUTDIR/rate_study.csv
set -euo pipefail
sample="${1:?usage: rate_study.sh SAMPLE.h5 OUTDIR RATE...}"
out="${2:?usage: rate_study.sh SAMPLE.h5 OUTDIR RATE...}"
shift 2
[ $# -ge 2 ] || { echo "rate_study: give at least two strain rates" >&2; exit 2; }
bin="${BIN:?BIN must point at the built tools}"
threads="${THREADS:-0}"
max_strain="${MAX_STRAIN:-0.02}"
mkdir -p "$out"
results=()
for r in "$@"; do
  f="$out/rate-$r.h5"
  [ -f "$f" ] || "$bin/pdsolve" "$sample" -o "$f" --strain-rate "$r" --max-strain "$max_strain" \
    --surface-correction "${SURFACE_CORRECTION:-affine}" --threads "$threads" -q
  results+=("$f")
done
"$bin/postproc" "${results[@]}" -o "$out/report" --group-by file -q
# summary.csv columns: file, scheme, cement_fraction, ucs_pa, youngs_modulus_pa, ..., steps, loop_wall_time_s
awk -F, -v rates="$*" '
  BEGIN { n = split(rates, r, " ") }
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  { ucs[NR - 1] = $col["ucs_pa"]; e[NR - 1] = $col["youngs_modulus_pa"];
    steps[NR - 1] = $col["steps"]; wall[NR - 1] = $col["loop_wall_time_s"] }
  END {
    slow = 1
    for (k = 2; k <= n; ++k) if (r[k] + 0 < r[slow] + 0) slow = k
    print "strain_rate,ucs_pa,youngs_modulus_pa,ucs_change,modulus_change,steps,loop_wall_time_s"
    for (k = 1; k <= n; ++k)
      printf "%s,%.10g,%.10g,%.4f,%.4f,%s,%s\n", r[k], ucs[k], e[k], ucs[k] / ucs[slow] - 1,
             e[k] / e[slow] - 1, steps[k], wall[k]
  }' "$out/report/summary.csv" > "$out/rate_study.csv.tmp"
mv "$out/rate_study.csv.tmp" "$out/rate_study.csv"
column -s, -t "$out/rate_study.csv" >&2 || cat "$out/rate_study.csv" >&2
