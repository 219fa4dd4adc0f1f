#!/usr/bin/env bash
# Time-step study (docs/solver.md §5): gathers the quick-sweep reports that
# `make -C pipelines timestep-study` made under each pdsolve time-step variant, and writes
#   DIR/timestep.csv  per sample (scheme/fraction/seedK) and variant: UCS, E (platen strain),
#                     steps and pdsolve loop wall time [s], and the change of UCS and E against
#                     the REFERENCE variant's run of the same sample (paired: same sample file)
#   DIR/timestep.txt  per sample kind (scheme/fraction) and variant: n, UCS mean ± sample std
#                     over the seeds, the paired change of UCS and of E (mean ± sample std over
#                     the seeds), and the steps of all its samples against the first variant's
#
# usage: timestep_study.sh DIR REFERENCE VARIANT...   (reads DIR/<VARIANT>/quick-sweep/report/)
set -euo pipefail
dir="${1:?usage: timestep_study.sh DIR REFERENCE VARIANT...}"
reference="${2:?usage: timestep_study.sh DIR REFERENCE VARIANT...}"
shift 2
[ $# -ge 2 ] || { echo "timestep_study: give at least two variants" >&2; exit 2; }
case " $* " in *" $reference "*) ;; *) echo "timestep_study: the reference $reference is not among the variants: $*" >&2; exit 2 ;; esac

rows="$dir/timestep.rows.tmp"
: > "$rows"
for v in "$@"; do
  f="$dir/$v/quick-sweep/report/summary.csv"
  [ -f "$f" ] || { echo "timestep_study: $f is missing: run make -C pipelines timestep-study" >&2; exit 1; }
  # summary.csv: columns found by name; the sample is the result file's samples/S/F/seedK.
  awk -F, -v v="$v" -v f="$f" '
    NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i
              split("file ucs_pa youngs_modulus_pa steps loop_wall_time_s", w, " ")
              for (k in w) if (!(w[k] in c)) { printf "timestep_study: %s has no column %s\n", f, w[k] > "/dev/stderr"; exit 1 }
              next }
    { s = $c["file"]; sub(/.*samples\//, "", s); sub(/\/result\.h5$/, "", s)
      print s "," v "," $c["ucs_pa"] "," $c["youngs_modulus_pa"] "," $c["steps"] "," $c["loop_wall_time_s"] }' "$f" >> "$rows"
done

csv="$dir/timestep.csv"
awk -F, -v ref="$reference" '
  { key[NR] = $1; var[NR] = $2; u[NR] = $3; e[NR] = $4; st[NR] = $5; t[NR] = $6
    if ($2 == ref) { ru[$1] = $3; re[$1] = $4 } }
  END {
    print "sample,variant,ucs_pa,youngs_modulus_pa,steps,loop_wall_time_s,ucs_change,youngs_modulus_change"
    for (i = 1; i <= NR; ++i) {
      if (!(key[i] in ru)) { printf "timestep_study: %s has no %s run\n", key[i], ref > "/dev/stderr"; bad = 1; continue }
      printf "%s,%s,%s,%s,%s,%s,%.4f,%.4f\n", key[i], var[i], u[i], e[i], st[i], t[i], u[i] / ru[key[i]] - 1, e[i] / re[key[i]] - 1 }
    exit bad }' "$rows" > "$csv.tmp"
rm -f "$rows"

txt="$dir/timestep.txt"
awk -F, -v ref="$reference" -v first="$1" '
  function sd(s, q, n) { return n > 1 ? sqrt((q - s * s / n) / (n - 1)) : 0 }
  NR == 1 { next }
  { kind = $1; sub(/\/seed[0-9]+$/, "", kind); k = kind SUBSEP $2
    if (!(kind in seen)) { seen[kind] = 1; kinds[++nk] = kind }
    if (!($2 in vseen)) { vseen[$2] = 1; vars[++nv] = $2 }
    n[k]++; su[k] += $3; qu[k] += $3 * $3; sc[k] += $7; qc[k] += $7 * $7; se[k] += $8; qe[k] += $8 * $8
    steps[k] += $5 }
  END {
    printf "paired changes against %s (the same sample), mean ± sample std over the seeds; steps of all\n", ref
    printf "the kind'"'"'s samples against %s'"'"'s\n", first
    printf "%-22s %-9s %2s %20s %18s %18s %8s\n", "sample", "variant", "n", "UCS [MPa]", "UCS change", "E change", "steps"
    for (a = 1; a <= nk; ++a)
      for (b = 1; b <= nv; ++b) {
        k = kinds[a] SUBSEP vars[b]; f = kinds[a] SUBSEP first
        if (!(k in n)) continue
        m = n[k]
        printf "%-22s %-9s %2d %9.3f ± %-8.3f %+7.2f ± %-5.2f %% %+7.2f ± %-5.2f %% %8.2f\n", kinds[a], vars[b], m,
          su[k] / m / 1e6, sd(su[k], qu[k], m) / 1e6, 100 * sc[k] / m, 100 * sd(sc[k], qc[k], m),
          100 * se[k] / m, 100 * sd(se[k], qe[k], m), steps[k] / steps[f] }
  }' "$csv.tmp" > "$txt.tmp"
mv "$csv.tmp" "$csv"
mv "$txt.tmp" "$txt"
cat "$txt"
