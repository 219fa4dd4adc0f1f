#!/usr/bin/env bash
# The README's quickstart at its real size (100 rocks packed in a 75 mm mould, D 50 × H 100 mm
# samples, h = 3.3 mm; ≈ 3 min wall
# on 2 cores): the smoke pipeline is half that size and once passed where this one failed
# (a clog fragment held the top platen off the sample: UCS 23 kPa, docs/pack.md §9).
# Asserts the report, every sample's rock fraction, and, for every cemented sample, a UCS of
# at least 0.5 MPa: the
# quickstart's samples give 1.7–7 MPa, the paper's CGMs ≈ 1–20 MPa, and a sample without a
# load path gives kPa. The pure-cement and granite cylinders rerun from the committed
# calibration must reach their measured UCS (check_cylinders).
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"

make -C "$root/pipelines" quickstart OUT="$work" BIN="$bindir" THREADS=1 -j 2 > "$work/make.log" 2>&1 ||
  fail "make quickstart exited $?: $(tail -5 "$work/make.log")"
check_summary "$work/quickstart/report" 0.5e6
check_cylinders "$work/cylinder/report"
# The paper's samples hold 48-52 % rock; ours are cut from the dense interior of a packing
# wider than the sample (0.509-0.521 over packing seeds 1-3, docs/pipelines.md). 0.54 leaves
# room for another seed's scatter (±0.01); the cut of a mould as wide as the sample gave 0.33.
check_rock_fraction "$work/samples" 0.48 0.54
cut -d, -f1-6 "$work/quickstart/report/summary.csv" 2>/dev/null
[ "$failures" -eq 0 ] && echo "pipeline quickstart: all checks passed"
exit "$failures"
