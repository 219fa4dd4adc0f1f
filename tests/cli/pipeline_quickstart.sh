#!/usr/bin/env bash
# The README's quickstart at its real size (100 rocks packed in a 75 mm mould, D 50 × H 100 mm
# samples, h = 3.3 mm), up to what is cheap: its packing, its three samples and the pure-cement
# and granite calibration cylinders, loaded to failure (≈ 2 min of CPU of the run's ≈ 10).
# The samples' pdsolve runs are the committed reference data/reference/pipeline-quickstart.csv,
# which pipeline_quickstart_reference.sh (label `reference`) remakes in full and checks (a
# cemented UCS of at least 0.5 MPa among them). Here:
# - the cylinders rerun from the committed calibration of this resolution reach their measured
#   UCS and the material's E (check_cylinders): the solver still holds the calibration;
# - every sample's rock fraction lies in the paper's band (check_rock_fraction);
# - the samples are the reference's: the same point count within 1 % and the same rock,
#   cement and void fractions within 0.002 (the bound CementReference allows; on the machine
#   that made the file they are identical, another CPU under -march=native may move a rock
#   of the packing), so the reference's UCS and E are this code's samples' answer.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"

mapfile -t samples < <(quickstart_sample_files "$work")
[ "${#samples[@]}" -eq 3 ] || fail "the quickstart names ${#samples[@]} samples, expected 3: ${samples[*]}"
make -C "$root/pipelines" cylinder "${samples[@]}" OUT="$work" BIN="$bindir" THREADS=1 -j 2 > "$work/make.log" 2>&1 ||
  fail "make cylinder and the quickstart's samples exited $?: $(tail -5 "$work/make.log")"
check_cylinders "$work/cylinder/report"
# The paper's samples hold 48-52 % rock; ours are cut from the dense interior of a packing
# wider than the sample (0.509-0.521 over packing seeds 1-3, docs/pipelines.md). 0.54 leaves
# room for another seed's scatter (±0.01); the cut of a mould as wide as the sample gave 0.33.
check_rock_fraction "$work/samples" 0.48 0.54
compare_reference "$quickstart_reference" '[.](points|rock_fraction|cement_fraction|void_fraction)$' \
  "fraction=abs:0.002 points=rel:0.01" < <(sample_rows "$work/samples")
[ "$failures" -eq 0 ] && echo "pipeline quickstart: all checks passed"
exit "$failures"
