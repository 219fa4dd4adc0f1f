#!/usr/bin/env bash
# The README's quickstart in full (ctest label `reference`: ≈ 10 min of CPU, on demand:
# scripts/test.sh -L reference): make quickstart at its real size, its report, and
# data/reference/pipeline-quickstart.csv, which CI's pipeline_quickstart.sh reads.
# The smoke pipeline is half that size and once passed where this one failed (a clog fragment
# held the top platen off the sample: UCS 23 kPa, docs/pack.md §9), so every cemented sample
# must reach 0.5 MPa: the quickstart's give 4–18 MPa, the paper's CGMs ≈ 1–20 MPa, and a sample
# without a load path kPa. Then each sample's points, fractions, UCS, E and strain at the peak
# against the committed file: identical on the machine that made it; elsewhere the fractions
# within 0.002 and the points within 1 % (as in CI), UCS within 5 % and E and the peak strain
# within 10 % (another CPU's rounding moves where a sample fails: removing one 0.6 mm³ body
# moved the campaign's UCS by up to 3.8 % and E by up to 8.8 %, docs/validation.md §7).
# PDCGM_WRITE_REFERENCE=1 writes the file from this run instead.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"

make -C "$root/pipelines" quickstart OUT="$work" BIN="$bindir" THREADS=1 -j 2 > "$work/make.log" 2>&1 ||
  fail "make quickstart exited $?: $(tail -5 "$work/make.log")"
check_summary "$work/quickstart/report" 0.5e6
check_cylinders "$work/cylinder/report"
check_rock_fraction "$work/samples" 0.48 0.54
cut -d, -f1-6 "$work/quickstart/report/summary.csv" 2>/dev/null
rows="$( (sample_rows "$work/samples"; result_rows "$work/quickstart/report/summary.csv") 2>/dev/null)"
if [ "${PDCGM_WRITE_REFERENCE:-0}" = 1 ]; then
  [ "$failures" -eq 0 ] || { echo "not writing a reference from a failed run"; exit "$failures"; }
  write_reference "$quickstart_reference" \
    "the README's quickstart (make -C pipelines quickstart THREADS=1, tests/cli/pipeline_quickstart_reference.sh): its three samples (points, fractions; UCS, E, strain at the peak) and the pure-cement cylinder" \
    "PDCGM_WRITE_REFERENCE=1 ctest --test-dir build -R cli.pipeline_quickstart_reference" <<< "$rows"
else
  compare_reference "$quickstart_reference" '.' \
    "fraction=abs:0.002 points=rel:0.01 ucs_pa=rel:0.05 youngs_modulus_pa=rel:0.1 strain_at_peak=rel:0.1" <<< "$rows"
fi
[ "$failures" -eq 0 ] && echo "pipeline quickstart reference: all checks passed"
exit "$failures"
