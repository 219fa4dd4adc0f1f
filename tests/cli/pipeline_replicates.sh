#!/usr/bin/env bash
# pipelines/Makefile's bookkeeping after a finished run, in seconds: stand-in tools that only
# create the file each step names (-o) run the sweeps scheme2, brazilian and triaxial at one
# replicate, then `make -n` plans the same goals again. Asserted: the first run deletes nothing
# it made (make prints `rm ...` when it removes an intermediate file: it once removed every
# sample.h5); an up-to-date tree plans no step; REPLICATES=2 plans exactly the second
# replicate's packing, samples and results and the three reports, and a seed added to
# TRIAXIAL_SAMPLES its sample, its runs and the report. A bare `.SECONDARY:` made every target
# intermediate in GNU make 4.3, and make then planned nothing at all for a larger REPLICATES.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"

# The stand-in for every tool: the file (or, for rockgen's rocks and postproc's report, the
# folder) after -o, created empty.
fake="$work/bin"
mkdir -p "$fake"
cat > "$fake/tool" <<'EOF'
#!/usr/bin/env bash
tool="$(basename "$0")" out=
while [ $# -gt 0 ]; do [ "$1" = -o ] && out="$2"; shift; done
if [ "$tool" = postproc ] || { [ "$tool" = rockgen ] && [ "${out%.stl}" = "$out" ]; }; then
  mkdir -p "$out" && touch "$out/summary.csv" "$out/mohr_coulomb.csv" "$out/rocks.csv"
else
  mkdir -p "$(dirname "$out")" && touch "$out"
fi
EOF
chmod +x "$fake/tool"
for t in rockgen mesh2points pack cement pdsolve postproc; do ln -s tool "$fake/$t"; done

out="$work/out"
# The default resolution: its calibration is committed (data/calibration/), so none is made.
vars=(OUT="$out" BIN="$fake" THREADS=1 SCHEME2_FRACTIONS=0.265 BRAZILIAN_SAMPLES=clogs/0.265
      PRESSURES="0 2e6" TRIAXIAL_SAMPLES=clogs/0.265/seed1)
goals=(scheme2 brazilian triaxial)
mk() { make -C "$root/pipelines" --no-print-directory "${goals[@]}" "${vars[@]}" "$@" 2>&1; }
# The tool steps of a plan, one line each: the tool and the file it writes, under OUT.
steps() { grep -o "^$fake/[a-z0-9]* .* -o [^ ]*" | sed -E "s|^$fake/([a-z0-9]*) .* -o $out/|\1 |" | sort; }

mk > "$work/run.log" || fail "the first run exited $?: $(tail -5 "$work/run.log")"
grep '^rm ' "$work/run.log" && fail "the first run deleted files it made (above)"
for f in samples/clogs/0.265/seed1/sample.h5 brazilian/clogs/0.265/seed1/sample.h5 \
         triaxial/clogs/0.265/seed1/sample.h5 packings/seed1/packing.h5 cylinder/sample.h5 \
         brazilian/pure-cement-sample.h5 scheme2/report/summary.csv triaxial/report/summary.csv; do
  [ -f "$out/$f" ] || fail "the first run left no $f"
done

# Up to date: no step planned.
planned="$(mk -n | grep -F "$fake/")"
[ -z "$planned" ] || fail "an up-to-date tree plans steps: $planned"

# One replicate more: packing 2, its three samples (uniaxial, disc; triaxial takes its samples
# from TRIAXIAL_SAMPLES, not REPLICATES), their results and the reports of scheme2 and brazilian.
want="cement brazilian/clogs/0.265/seed2/sample.h5
cement samples/clogs/0.265/seed2/sample.h5
pack packings/seed2/packing.h5
pdsolve brazilian/clogs/0.265/seed2/result.h5
pdsolve samples/clogs/0.265/seed2/result.h5
postproc brazilian/report
postproc scheme2/report"
mk -n REPLICATES=2 > "$work/replicates.log"
planned="$(steps < "$work/replicates.log")"
[ "$planned" = "$want" ] || fail "REPLICATES=2 plans
$planned
expected
$want"
grep '^rm ' "$work/replicates.log" && fail "REPLICATES=2 would delete files (above)"

# A seed added to TRIAXIAL_SAMPLES: its sample from packing 2, its run at each pressure, the report.
want="cement triaxial/clogs/0.265/seed2/sample.h5
pack packings/seed2/packing.h5
pdsolve triaxial/clogs/0.265/seed2/p0.h5
pdsolve triaxial/clogs/0.265/seed2/p2e6.h5
postproc triaxial/report"
goals=(triaxial)
planned="$(mk -n TRIAXIAL_SAMPLES="clogs/0.265/seed1 clogs/0.265/seed2" | steps)"
[ "$planned" = "$want" ] || fail "a new triaxial seed plans
$planned
expected
$want"

[ "$failures" -eq 0 ] && echo "pipeline replicates: all checks passed"
exit "$failures"
