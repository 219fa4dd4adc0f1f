#!/usr/bin/env bash
# The smoke pipeline end to end (issue 7): generated rocks → mesh2points → pack → cement (one
# sample per scheme) → pdsolve → postproc, and the pure-cement cylinder. Asserts a finite,
# positive UCS and Young's modulus for every sample, one row per sample, and the PNGs; then
# the reduced paper campaign (smoke-paper) and its figures and claim lines; and the smoke's
# clogs sample on the shipped NIST particle scans (PARTICLES=nist).
# With SLURM_CONF set (a running Slurm, scripts/slurm-local.sh), the clogs sample of the same
# sweep goes through sbatch job arrays into a second folder and must give the same row of
# summary.csv; where pdsolve has MPI, its task there runs it on 2 MPI ranks (RANKS=2), which
# must not change a digit (one sample: the path is what is tested here; cli.mpi runs every
# kind of sample on 1-3 ranks); then the smoke's Brazilian discs (smoke-brazilian) the same way.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"
# Every cemented sample at least 0.5 MPa (the smoke's give 5–16 MPa): a platen that does not
# reach the skeleton reads kPa (the quickstart's check; its full run is a reference now).
check_report() { check_summary "$1/smoke/quickstart/report" 0.5e6; }

make -C "$root/pipelines" smoke OUT="$work/local" BIN="$bindir" THREADS=1 -j 2 > "$work/local.log" 2>&1 ||
  fail "make smoke exited $?: $(tail -5 "$work/local.log")"
check_report "$work/local"
check_cylinders "$work/local/smoke/cylinder/report"
# The smoke's rocks (7-10 mm) reach the paper's band too once the contact balls are as fine
# relative to them as the quickstart's (PACK_BALL_SPACING; 0.503-0.521 over seeds 1-3).
check_rock_fraction "$work/local/smoke/samples" 0.48 0.54
cat "$work/local/smoke/quickstart/report/summary.csv" 2>/dev/null | cut -d, -f1-6

# The campaign's whole path at CI size (issue 19): `paper` with two fractions per scheme and
# two replicates (smoke-paper, sharing the smoke's packing, cylinder and samples). Its report
# must hold every figure, campaign.csv with n = 2 per point, and a verdict line per claim; a
# claim that does not hold is not a failure here (docs/validation.md §7 reads the full campaign).
make -C "$root/pipelines" smoke-paper OUT="$work/local" BIN="$bindir" THREADS=1 -j 2 > "$work/paper.log" 2>&1 ||
  fail "make smoke-paper exited $?: $(tail -5 "$work/paper.log")"
paper="$work/local/smoke/paper/report"
for f in summary.csv campaign.csv paper_check.txt ucs_vs_cement.png modulus_vs_cement.png \
         stress_strain_bonds.png stress_strain_clogs.png stress_strain_clogs-defects.png \
         damage_bonds.png damage_clogs.png damage_clogs-defects.png; do
  [ -s "$paper/$f" ] || fail "the reduced campaign's report has no $f"
done
for f in "$paper"/*.png; do
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
done
# campaign.csv: the six sweep points, each of two samples (n is the third column).
points="$(awk -F, 'NR > 1 && $1 != "none" && $3 == 2' "$paper/campaign.csv" 2>/dev/null | wc -l)"
[ "$points" -eq 6 ] || fail "campaign.csv has $points sweep points of n = 2, expected 6: $(cat "$paper/campaign.csv")"
claims=("UCS rises with φ in scheme 1" "UCS rises with φ in scheme 2" "UCS rises with φ in scheme 3"
        "E rises with φ in scheme 1" "E rises with φ in scheme 2" "E rises with φ in scheme 3"
        "scheme 1 (bonds) is the strongest" "lies above scheme 3 (clogs-defects) in 16.5–36.5 %, UCS"
        "lies above scheme 3 (clogs-defects) in 16.5–36.5 %, E" "steepest rise is in 11.5–26.5 % (stage DE), UCS"
        "steepest rise is in 11.5–26.5 % (stage DE), E" "slope jumps beyond 36.5 % (stage FC), UCS"
        "slope jumps beyond 36.5 % (stage FC), E")
for c in "${claims[@]}"; do
  grep -F -- "$c" "$paper/paper_check.txt" 2>/dev/null | grep -Eq ': (HOLDS|DOES NOT HOLD|CANNOT TELL) — ' ||
    fail "paper_check.txt has no verdict line for \"$c\""
done
grep -v '^#' "$paper/paper_check.txt" 2>/dev/null | cut -c1-160

# The chain on the 24 CT-scanned NIST particles shipped in data/particles/nist-ma111 (issue 21
# item 1): PARTICLES=nist at smoke size, the clogs sample, the smoke's cylinder reused (times
# kept: make finds it up to date). The scans, flat and elongated limestone, pack looser than
# the generated rocks (0.46 here, 0.42 at the quickstart's size; docs/pipelines.md), so their
# band is wider: what is asserted is the whole path on the real shapes, not their density.
mkdir -p "$work/nist/smoke"
cp -rp "$work/local/smoke/cylinder" "$work/nist/smoke/"
make -C "$root/pipelines" smoke PARTICLES=nist SMOKE_SAMPLES=clogs/0.165 OUT="$work/nist" BIN="$bindir" \
  THREADS=1 -j 2 > "$work/nist.log" 2>&1 || fail "make smoke PARTICLES=nist exited $?: $(tail -5 "$work/nist.log")"
shapes="$(grep -o 'nist-ma111/stl/MA111-7-coarse-anm-[0-9]*\.stl' "$work/nist.log" | sort -u | wc -l)"
[ "$shapes" -eq 24 ] || fail "PARTICLES=nist meshed $shapes distinct NIST shapes, expected the 24 shipped"
nist_csv="$work/nist/smoke/quickstart/report/summary.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  $col["scheme"] == "clogs" { u = $col["ucs_pa"]; e = $col["youngs_modulus_pa"]; n++
    if (!(u + 0 > 0) || !(e + 0 > 0) || u ~ /nan|inf/ || e ~ /nan|inf/) { print "FAIL: NIST clogs: UCS " u ", E " e; bad = 1 } }
  END { if (n != 1) { print "FAIL: NIST summary.csv has " n + 0 " clogs rows, expected 1"; bad = 1 }; exit bad }' \
  "$nist_csv" 2> /dev/null || fail "the NIST smoke's summary.csv ($nist_csv) lacks a valid clogs row"
check_rock_fraction "$work/nist/smoke/samples" 0.40 0.54
cut -d, -f1-8 "$nist_csv" 2> /dev/null

if [ -n "${SLURM_CONF:-}" ] && command -v sbatch > /dev/null; then
  # The particles and packing are deterministic: reuse them, and the calibration cylinders
  # (their times kept, so make finds them up to date; cli.mpi runs a cylinder on 2 and 3
  # ranks), so the array tasks redo only the samples (cement → pdsolve) and the report.
  mkdir -p "$work/slurm/smoke"
  cp -rp "$work/local/smoke/particles" "$work/local/smoke/packings" "$work/local/smoke/cylinder" "$work/slurm/smoke/"
  ranks=1
  if command -v mpirun > /dev/null && ldd "$bindir/pdsolve" | grep -q libmpi; then
    ranks=2
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  fi
  SLURM_WAIT=1 SLURM_CPUS=1 make -C "$root/pipelines" smoke SCHEDULER=slurm RANKS="$ranks" OUT="$work/slurm" \
    BIN="$bindir" SMOKE_SAMPLES=clogs/0.165 > "$work/slurm.log" 2>&1 ||
    fail "make smoke SCHEDULER=slurm RANKS=$ranks exited $?: $(tail -5 "$work/slurm.log")"
  if [ "$ranks" -gt 1 ]; then
    for r in "$work"/slurm/smoke/samples/*/*/seed1/result.h5; do
      h5dump -a /history/mpi_ranks "$r" 2>/dev/null | grep -q "(0): 2" || fail "$r did not run on 2 MPI ranks"
    done
  fi
  # Same numbers: the local report's rows of the clogs sample and the cylinder.
  slurm_csv="$work/slurm/smoke/quickstart/report/summary.csv"
  [ -f "$slurm_csv" ] || fail "no $slurm_csv"
  diff <(grep -E '^file,|/clogs/0\.165/|/pure-cement\.h5,' "$work/local/smoke/quickstart/report/summary.csv" | cut -d, -f1-13) \
       <(cut -d, -f1-13 "$slurm_csv") ||
    fail "the Slurm sweep's summary.csv differs from the local one"
  grep -q "samples" "$work/slurm.log" || fail "no job arrays were submitted: $(tail -3 "$work/slurm.log")"
  # The Brazilian disc through the same path (issue 23 item 3): the clogs disc cut from the
  # same packing and the pure-cement disc, each a positive, finite σ_t in the report.
  SLURM_WAIT=1 SLURM_CPUS=1 make -C "$root/pipelines" smoke-brazilian SCHEDULER=slurm RANKS="$ranks" OUT="$work/slurm" \
    BIN="$bindir" > "$work/slurm-brazilian.log" 2>&1 ||
    fail "make smoke-brazilian SCHEDULER=slurm RANKS=$ranks exited $?: $(tail -5 "$work/slurm-brazilian.log")"
  disc_csv="$work/slurm/smoke/brazilian/report/summary.csv"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { s = $col["tensile_strength_pa"]; n++; printf "Brazilian %s: sigma_t %s Pa\n", $1, s
      if (!(s + 0 > 0) || s ~ /nan|inf/) bad = 1 }
    END { exit bad || n != 2 }' "$disc_csv" 2> /dev/null ||
    fail "the Slurm Brazilian report ($disc_csv) lacks two discs with a positive sigma_t: $(cat "$disc_csv" 2>&1 | cut -c1-200)"
fi
[ "$failures" -eq 0 ] && echo "pipeline smoke: all checks passed"
exit "$failures"
