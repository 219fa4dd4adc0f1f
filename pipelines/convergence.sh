#!/usr/bin/env bash
# Resolution convergence (docs/validation.md §5): gathers the quick-sweep reports that
# `make -C pipelines convergence` made at each lattice spacing, and writes
#   DIR/convergence.csv              per spacing and sample: n, mean and sample std of UCS and of
#                                    E (platen and extensometer strain), the change of each mean
#                                    against the finest spacing, and the cost: mean points and
#                                    mean pdsolve loop wall time [s] of one sample; and the same
#                                    seed's change (the finest spacing's lowest seed, paired)
#   DIR/convergence_calibration.csv  per spacing: both calibrated s_c and their cylinders' UCS, E
#   DIR/convergence.png (.dat, .gp)  UCS, E platen and E extensometer against h, ± 1 std
#   DIR/convergence.txt              per sample: the coarsest spacing whose UCS and E are within
#                                    TOL (default 5 %) of the finest spacing's, for the same seed
#                                    and for the means over seeds; per
#                                    spacing: what one sample costs
#
# usage: convergence.sh DIR SPACING...   (coarse to fine; reads DIR/h<SPACING>/quick-sweep/)
set -euo pipefail
dir="${1:?usage: convergence.sh DIR SPACING...}"
shift
[ $# -ge 2 ] || { echo "convergence: give at least two spacings" >&2; exit 2; }
tol="${TOL:-0.05}"
gnuplot_bin="${GNUPLOT:-gnuplot}"

rows="$dir/convergence.rows.tmp"
: > "$rows"
cal="$dir/convergence_calibration.csv"
head -1 "$dir/h$1/quick-sweep/calibration.csv" > "$cal.tmp"
for h in "$@"; do
  sweep="$dir/h$h/quick-sweep"
  for f in "$sweep/report/summary.csv" "$sweep/calibration.csv"; do
    [ -f "$f" ] || { echo "convergence: $f is missing: run make -C pipelines convergence" >&2; exit 1; }
  done
  sed -n 2p "$sweep/calibration.csv" >> "$cal.tmp"
  horizon="$(sed -n 2p "$sweep/calibration.csv" | cut -d, -f2)"
  # summary.csv: columns found by name (later columns are appended over time; reports made
  # before 2026-12-23 named the loop's wall time loop_wall_time).
  awk -F, -v h="$h" -v d="$horizon" -v f="$sweep/report/summary.csv" '
    BEGIN { split("file scheme cement_fraction ucs_pa youngs_modulus_pa youngs_modulus_extensometer_pa points loop_wall_time_s", w, " ")
            for (i in w) want[w[i]] = 1 }
    NR == 1 {
      for (i = 1; i <= NF; ++i) c[$i] = i
      if (!("loop_wall_time_s" in c)) c["loop_wall_time_s"] = c["loop_wall_time"]
      for (k in want) if (!c[k]) { print "convergence: " f " has no column " k > "/dev/stderr"; exit 1 }
      next
    }
    {
      # The cement seed from the path of the pipelines (samples/SCHEME/FRACTION/seedK/);
      # otherwise the order of the row within its sample.
      key = $c["scheme"] SUBSEP $c["cement_fraction"]
      seed = match($c["file"], /seed[0-9]+/) ? substr($c["file"], RSTART + 4, RLENGTH - 4) + 0 : ++order[key]
      print h "," d "," $c["scheme"] "," $c["cement_fraction"] "," $c["ucs_pa"] "," \
            $c["youngs_modulus_pa"] "," $c["youngs_modulus_extensometer_pa"] "," $c["points"] "," \
            $c["loop_wall_time_s"] "," seed
    }' \
    "$sweep/report/summary.csv" >> "$rows"
done
mv "$cal.tmp" "$cal"

# Per (spacing, sample): mean and sample std; changes against the finest (last) spacing.
awk -F, -v finest="${!#}" -v order="$*" '
  BEGIN { ns = split(order, hs, " ") }
  {
    k = $1 SUBSEP $3 SUBSEP $4
    if (!(($3 SUBSEP $4) in seen)) { seen[$3 SUBSEP $4] = 1; samples[++m] = $3 SUBSEP $4 }
    horizon[$1] = $2
    n[k]++
    for (q = 1; q <= 3; ++q) { s[k, q] += $(4 + q); ss[k, q] += $(4 + q) * $(4 + q) }
    points[k] += $8; loop[k] += $9
    for (q = 1; q <= 3; ++q) v[k, $10, q] = $(4 + q)
    if ($1 == finest && (!((($3 SUBSEP $4) in paired)) || $10 < paired[$3 SUBSEP $4])) paired[$3 SUBSEP $4] = $10
  }
  END {
    print "spacing_m,horizon_m,scheme,cement_fraction,n,ucs_mean_pa,ucs_std_pa,youngs_modulus_mean_pa," \
          "youngs_modulus_std_pa,youngs_modulus_extensometer_mean_pa,youngs_modulus_extensometer_std_pa," \
          "ucs_change,youngs_modulus_change,youngs_modulus_extensometer_change,points_mean," \
          "loop_wall_time_mean_s,paired_seed,ucs_paired_change,youngs_modulus_paired_change," \
          "youngs_modulus_extensometer_paired_change"
    for (j = 1; j <= m; ++j) {
      split(samples[j], p, SUBSEP)
      f = finest SUBSEP samples[j]
      for (i = 1; i <= ns; ++i) {
        k = hs[i] SUBSEP samples[j]
        if (!(k in n)) continue
        line = hs[i] "," horizon[hs[i]] "," p[1] "," p[2] "," n[k]
        for (q = 1; q <= 3; ++q) {
          mean[q] = s[k, q] / n[k]
          var = n[k] > 1 ? (ss[k, q] - n[k] * mean[q] * mean[q]) / (n[k] - 1) : 0
          line = line "," sprintf("%.6g", mean[q]) "," sprintf("%.4g", var > 0 ? sqrt(var) : 0)
        }
        for (q = 1; q <= 3; ++q)
          line = line "," sprintf("%.4f", (f in n) ? mean[q] / (s[f, q] / n[f]) - 1 : 0)
        line = line "," sprintf("%.0f", points[k] / n[k]) "," sprintf("%.4g", loop[k] / n[k])
        # The same sample (the lowest seed of the finest spacing) at this spacing against the
        # finest: the effect of the resolution without the spread over seeds.
        P = paired[samples[j]]
        line = line "," P
        for (q = 1; q <= 3; ++q)
          line = line "," (((k, P, q) in v) ? sprintf("%.4f", v[k, P, q] / v[f, P, q] - 1) : "")
        print line
      }
    }
  }' "$rows" > "$dir/convergence.csv.tmp"
rm -f "$rows"
mv "$dir/convergence.csv.tmp" "$dir/convergence.csv"

# The coarsest spacing from which every finer spacing is within tol of the finest (rows are
# coarse to fine per sample; the finest is within by definition): for the same sample (seed)
# and for the means over seeds.
awk -F, -v tol="$tol" -v finest="${!#}" '
  function inside(a, b,  q) { for (q = a; q <= b; ++q) if ($q == "" || $q >= tol || $q <= -tol) return 0; return 1 }
  NR == 1 { next }
  {
    key = $3 " " $4 * 100 " %"
    if (!(key in mean)) { keys[++m] = key; mean[key] = ""; same[key] = ""; seed[key] = $17 }
    if (!inside(12, 14)) mean[key] = ""; else if (mean[key] == "") mean[key] = $1
    if (!inside(18, 20)) same[key] = ""; else if (same[key] == "") same[key] = $1
    if (!($1 in pts)) hs[++nh] = $1
    pts[$1] += $15; loop[$1] += $16; cnt[$1]++
  }
  function verdict(h) { return h == finest ? "none coarser than the finest" : h " m" }
  END {
    printf "coarsest spacing with UCS and both E within %g %% of the finest (%s m):\n", tol * 100, finest
    printf "  %-28s %-32s %s\n", "sample", "the same seed", "the means over seeds"
    for (j = 1; j <= m; ++j)
      printf "  %-28s %-32s %s\n", keys[j], verdict(same[keys[j]]) " (seed " seed[keys[j]] ")", verdict(mean[keys[j]])
    print "what one sample costs (mean over the samples; pdsolve loop only, as run):"
    for (j = 1; j <= nh; ++j)
      printf "  h %-8s m  %8.0f points  %8.1f s\n", hs[j], pts[hs[j]] / cnt[hs[j]], loop[hs[j]] / cnt[hs[j]]
  }' "$dir/convergence.csv" > "$dir/convergence.txt.tmp"
mv "$dir/convergence.txt.tmp" "$dir/convergence.txt"

# The plot: one block per sample in the .dat (gnuplot index), h in mm, MPa and GPa.
dat="$dir/convergence.dat"
awk -F, '
  NR == 1 { next }
  { key = $3 " " $4 * 100 " %"; if (!(key in b)) { b[key] = ++m; name[m] = key }
    line[b[key]] = line[b[key]] sprintf("%g %g %g %g %g %g %g\n", $1 * 1e3, $6 / 1e6, $7 / 1e6,
                                         $8 / 1e9, $9 / 1e9, $10 / 1e9, $11 / 1e9) }
  END { for (j = 1; j <= m; ++j) printf "# %s\n%s\n\n", name[j], line[j] }' \
  "$dir/convergence.csv" > "$dat"
titles="$(awk -F, 'NR > 1 { key = $3 " " $4 * 100 " %"; if (!(key in s)) { s[key] = 1; printf "%s\"%s\"", n++ ? " " : "", key } }' \
  "$dir/convergence.csv")"
cat > "$dir/convergence.gp" <<EOF
# gnuplot convergence.gp (in this folder) redraws convergence.png from convergence.dat
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1800,600 font "DejaVu Sans,16"
} else {
  set terminal png size 1800,600
}
set output "convergence.png"
array T[$(echo "$titles" | grep -o '"' | wc -l | awk '{print $1 / 2}')] = [$(echo "$titles" | sed 's/" "/", "/g')]
set multiplot layout 1,3 title "Resolution convergence (δ = $(awk -F, 'NR == 2 { printf "%.3g", $2 / $1 }' "$cal") h, both materials recalibrated at each h; mean ± std over cement seeds)"
set xlabel "lattice spacing h [mm]"
set xrange [0:*]
set yrange [0:*]
set grid
set key bottom right
set ylabel "UCS [MPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:2:3 with yerrorlines lw 2 pt 7 title T[i+1]
set ylabel "E, platen strain [GPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:4:5 with yerrorlines lw 2 pt 7 title T[i+1]
set ylabel "E, extensometer strain [GPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:6:7 with yerrorlines lw 2 pt 7 title T[i+1]
unset multiplot
EOF
(cd "$dir" && "$gnuplot_bin" convergence.gp)
column -s, -t "$dir/convergence.csv" | cut -c1-200 >&2 || true
cat "$dir/convergence.txt" >&2
