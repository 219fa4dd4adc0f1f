#!/usr/bin/env bash
# pdsolve under MPI (docs/mpi.md): a small cement cylinder with damage between rigid platens,
# run on 1, 2 and 3 ranks (oversubscribed), must give the serial run's /history and /frames
# bit for bit; a checkpoint written on 2 ranks restarts on 3 ranks (and on one process) to
# the same result; the same for a cemented granular sample with contact and PD platens, and
# for both with the affine surface correction. Skips when pdsolve was built without MPI or
# mpirun is missing.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pdsolve"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }

if ! command -v mpirun >/dev/null || ! command -v h5diff >/dev/null; then
  echo "SKIP: mpirun or h5diff not installed"
  exit 0
fi
if ! ldd "$bin" | grep -q libmpi; then
  echo "SKIP: pdsolve was built without MPI"
  exit 0
fi
# Ranks yield the core while they wait (ctest runs other tests beside this one).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1
mpi() { local np="$1"; shift; mpirun --oversubscribe -np "$np" "$@"; }
# on_ranks SERIAL NAME WHAT EVERY CMD...: CMD -o NAME<np>.h5 on 1, 2 and 3 ranks, each identical
# to the serial result SERIAL in every dataset; with EVERY > 0 the 2-rank run also keeps its
# checkpoint NAME_ck2.h5 every EVERY steps (writing one does not change the run).
on_ranks() {
  local serial="$1" name="$2" what="$3" every="$4" np ck
  shift 4
  for np in 1 2 3; do
    ck=()
    [ "$np" -eq 2 ] && [ "$every" -gt 0 ] &&
      ck=(--checkpoint-every "$every" --keep-checkpoint --checkpoint "${name}_ck2.h5")
    run mpi "$np" "$@" -o "$name$np.h5" "${ck[@]}"
    same "$serial" "$name$np.h5" "$what, $np ranks"
  done
}

# The cylinder of tests/cli/pdsolve.sh: 10 × 20 mm, lattice 1.25 mm, horizon 3.75 mm, loaded
# fast enough that bonds break within the run (post-peak stop at step 931). Its frames are the
# adaptive default (every 20 steps, doubled to 40 at step 640 with every other frame dropped,
# pd/frame_schedule.hpp): the 2-rank checkpoint, at step 500, is restarted across that thinning.
run "$bindir/rockgen" --cylinder 0.01:0.02 -o cyl.stl
run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --material cement \
  --horizon 0.00375 -o cyl.h5 -q
run "$bindir/cement" cyl.h5 --platens rigid -o sample.h5 -q
solve=("$bin" sample.h5 --no-contact --strain-rate 20 --max-strain 0.004 --history-every 20
       --threads 1 -q)
run "${solve[@]}" -o serial.h5


broken="$(h5dump -d /history/broken_bonds serial.h5 | grep -o '[0-9.e+]*' | tail -1)"
awk -v b="$broken" 'BEGIN { exit !(b + 0 > 0) }' || fail "the serial run broke no bond (b = $broken): damage untested"

on_ranks serial.h5 np "cylinder" 500 "${solve[@]}"
h5dump -a /history/mpi_ranks np3.h5 2>/dev/null | grep -q "3" || fail "np3.h5 lacks /history@mpi_ranks = 3"
h5dump -a /history/mpi_communication_share np2.h5 >/dev/null 2>&1 || fail "np2.h5 lacks /history@mpi_communication_share"

# Restart across rank counts: the 2-rank run's checkpoint, continued on 3 ranks and on one
# process.
[ -f np_ck2.h5 ] || fail "the 2-rank run kept no checkpoint np_ck2.h5"
run mpi 3 "$bin" --restart np_ck2.h5 -o restart3.h5 --threads 1 -q
same serial.h5 restart3.h5 "2-rank checkpoint restarted on 3 ranks"
run "$bin" --restart np_ck2.h5 -o restart1.h5 --threads 1 -q
same serial.h5 restart1.h5 "2-rank checkpoint restarted on one process"

# The rate schedule (--fast-loading): its slow-down starts at the step where the bonds broken
# on all ranks together reach its share, the serial run's step.
run "${solve[@]}" --fast-loading 4 -o fast_serial.h5
run mpi 2 "${solve[@]}" --fast-loading 4 -o fast2.h5
same fast_serial.h5 fast2.h5 "rate schedule, 2 ranks"

# A cemented granular sample between PD platen bodies: rocks, clogs and interface bonds that
# break, the touch-aware contact between the bodies (rock–rock, rock–platen, crack faces),
# friction, the measured step bound (Δt lowered as contacts form), run to the post-peak stop
# on 1, 2 and 3 ranks: every dataset the serial run's; a 2-rank checkpoint continued on 3
# ranks and on one process, and a serial one on 2 ranks, the same again.
run "$bindir/rockgen" -n 12 --size 0.008:0.010 --seed 1 -o rocks -q
run "$bindir/mesh2points" rocks/*.stl --method lattice --spacing 0.002 --horizon 0.006 -o particles.h5 -q
run "$bindir/pack" particles.h5 -o packing.h5 --count 24 --mould-diameter 0.02 --friction 0.5 --model rigid \
  --seed 1 -q
# (--interface-factor 1: interface bonds as strong as the cement's, 1e-4, as before the factor
# existed. The run stops post-peak at step 435, so the checkpoints below are at step 200.)
run "$bindir/cement" packing.h5 -o cgm.h5 --scheme clogs --cement-fraction 0.165 --diameter 0.02 --height 0.02 \
  --spacing 0.002 --cement-method lattice --rock-method lattice --cement-horizon 0.006 --platens body \
  --min-point-distance 0.5 --platen-thickness 0.004 --interface-factor 1 -q
# Plain LPS for the contact and mass-scaling checks (their thin bodies step at the bonds'
# bound under the affine correction); the affine runs below switch it on.
cgm=("$bin" cgm.h5 --surface-correction none --strain-rate 20 --max-strain 0.01 --history-every 10 --output-every 200 --threads 1 -q)
run "${cgm[@]}" -o cgm_serial.h5
stop="$(h5dump -a /history/stop_reason cgm_serial.h5 | grep -o 'post-peak')"
[ "$stop" = "post-peak" ] || fail "the serial CGM run did not reach its post-peak stop"
awk -v c="$(h5dump -d /history/contacting_points cgm_serial.h5 | grep -o '[0-9]*' | sort -n | tail -1)" \
  'BEGIN { exit !(c + 0 > 0) }' || fail "no sample point touched a platen in the CGM run: contact untested"
on_ranks cgm_serial.h5 cgm "CGM sample with contact" 200 "${cgm[@]}"
# The LPS stability limit and the points stepped past it (docs/solver.md §5) are a minimum and
# a count over all ranks: the serial run's on 2 and 3 ranks.
attr() { h5dump -m %.17g -a "/history/$2" "$1" 2>/dev/null | sed -n 's/.*(0): *//p'; }
lps="$(attr cgm_serial.h5 stable_time_step_lps)"
awk -v l="$lps" 'BEGIN { exit !(l + 0 > 0 && l + 0 < 1) }' || fail "cgm_serial.h5: /history@stable_time_step_lps '$lps' is not a positive step"
for np in 2 3; do
  for a in stable_time_step_lps stiff_points; do
    [ "$(attr "cgm$np.h5" $a)" = "$(attr cgm_serial.h5 $a)" ] ||
      fail "/history@$a on $np ranks '$(attr "cgm$np.h5" $a)', serial '$(attr cgm_serial.h5 $a)'"
  done
done
run mpi 3 "$bin" --restart cgm_ck2.h5 -o cgm_restart3.h5 --threads 1 -q
same cgm_serial.h5 cgm_restart3.h5 "CGM 2-rank checkpoint restarted on 3 ranks"
run "$bin" --restart cgm_ck2.h5 -o cgm_restart1.h5 --threads 1 -q
same cgm_serial.h5 cgm_restart1.h5 "CGM 2-rank checkpoint restarted on one process"
run "${cgm[@]}" -o cgm_s.h5 --checkpoint-every 200 --keep-checkpoint --checkpoint cgm_ck1.h5
run mpi 2 "$bin" --restart cgm_ck1.h5 -o cgm_restart12.h5 --threads 1 -q
same cgm_serial.h5 cgm_restart12.h5 "CGM serial checkpoint restarted on 2 ranks"

# A run whose points move farther than the ghost layer covers stops with the reason: with its
# initial overlaps kept this sample blows apart (docs/contact.md §4), by more than the margin.
mpi 2 "${cgm[@]}" --keep-initial-overlap -o burst.h5 >out.txt 2>err.txt
[ $? -ne 0 ] || fail "a 2-rank run that outgrew its ghost layer did not fail"
grep -q "ghost layer's margin" err.txt || fail "the run that outgrew its ghosts does not say why: $(head -3 err.txt)"
[ ! -e burst.h5 ] || fail "the stopped run left burst.h5"

# Mass scaling with a cap that binds (the cap is spent in ascending point order whatever the
# rank count): 3 ranks and a 2-rank checkpoint (step 200: the run stops post-peak at 440)
# continued on 3 ranks give the serial run.
scaled=("${cgm[@]}" --mass-scaling bonds --max-added-mass 0.05)
run "${scaled[@]}" -o ms_serial.h5
run mpi 3 "${scaled[@]}" -o ms3.h5
same ms_serial.h5 ms3.h5 "mass-scaled CGM sample, 3 ranks"
run mpi 2 "${scaled[@]}" -o ms2.h5 --checkpoint-every 200 --keep-checkpoint --checkpoint ms_ck2.h5
run mpi 3 "$bin" --restart ms_ck2.h5 -o ms_restart3.h5 --threads 1 -q
same ms_serial.h5 ms_restart3.h5 "mass-scaled 2-rank checkpoint restarted on 3 ranks"
awk -v f="$(h5dump -a /history/added_mass_fraction ms3.h5 | grep -o '0\.[0-9e-]*' | head -1)" \
  'BEGIN { exit !(f > 0.04 && f <= 0.05) }' || fail "the mass-scaled run did not spend its cap of 5 %"

# Dynamic relaxation (load steps relaxed by adr, its residual and damping sums taken in the
# serial order): the cylinder to its post-peak stop on 2 and 3 ranks.
relax=("$bin" sample.h5 --no-contact --integrator adr --max-strain 0.004 --threads 1 -q)
run "${relax[@]}" -o adr_serial.h5
run mpi 2 "${relax[@]}" -o adr2.h5
run mpi 3 "${relax[@]}" -o adr3.h5
for np in 2 3; do same adr_serial.h5 "adr$np.h5" "adr, $np ranks"; done

# The affine surface correction (docs/solver.md §3): P⁻¹ set up over the owned rows, the
# ghosts' force tensors T from their owners each step, the fallback to plain LPS of a point
# that lost a bond decided in its owner's row. The cylinder elastic (no bond breaks) and the
# CGM sample with damage and contact, on 1, 2 and 3 ranks; the CGM sample's 2-rank checkpoint
# (step 400, bonds broken: the fallback restored from the intact flags) continued on one
# process and on 3 ranks.
elastic=("$bin" sample.h5 --no-contact --no-damage --surface-correction affine --strain-rate 20
         --max-strain 0.002 --history-every 20 --output-every 100 --threads 1 -q)
run "${elastic[@]}" -o aff_serial.h5
on_ranks aff_serial.h5 aff "elastic cylinder, affine correction" 0 "${elastic[@]}"
affine=("${cgm[@]/#none/affine}")
run "${affine[@]}" -o cgm_aff_serial.h5
stress() { h5dump -d /history/stress -y -w 0 "$1" | sed -n '/DATA {/,/}/p'; }
[ "$(stress cgm_serial.h5)" != "$(stress cgm_aff_serial.h5)" ] ||
  fail "the CGM sample's stress is the same with and without the affine correction: correction untested"
awk -v b="$(h5dump -d /history/broken_bonds cgm_aff_serial.h5 | grep -o '[0-9.e+]*' | tail -1)" \
  'BEGIN { exit !(b + 0 > 0) }' || fail "the affine CGM run broke no bond: the fallback to plain LPS untested"
on_ranks cgm_aff_serial.h5 cgm_aff "CGM sample, affine correction" 400 "${affine[@]}"
run "$bin" --restart cgm_aff_ck2.h5 -o cgm_aff_restart1.h5 --threads 1 -q
same cgm_aff_serial.h5 cgm_aff_restart1.h5 "affine CGM 2-rank checkpoint restarted on one process"
run mpi 3 "$bin" --restart cgm_aff_ck2.h5 -o cgm_aff_restart3.h5 --threads 1 -q
same cgm_aff_serial.h5 cgm_aff_restart3.h5 "affine CGM 2-rank checkpoint restarted on 3 ranks"

# The measured bond step bound (docs/solver.md §5): the Lanczos probe's sums in the global
# point order and its start vector by global index, so the step and the run are the serial
# one's on 2 ranks (affine CGM sample: ghosts, contact, damage), and its 2-rank checkpoint
# continues on one process to the same result.
measured=("${affine[@]}" --bond-step-bound measured)
run "${measured[@]}" -o meas_serial.h5
run mpi 2 "${measured[@]}" -o meas2.h5 --checkpoint-every 200 --keep-checkpoint --checkpoint meas_ck2.h5
same meas_serial.h5 meas2.h5 "measured step bound, affine CGM sample, 2 ranks"
run "$bin" --restart meas_ck2.h5 -o meas_restart1.h5 --threads 1 -q
same meas_serial.h5 meas_restart1.h5 "measured step bound, 2-rank checkpoint restarted on one process"
[ "$(attr meas_serial.h5 time_step)" != "$(attr cgm_aff_serial.h5 time_step)" ] ||
  fail "the measured bound gave the estimate's step: measurement untested"

[ "$failures" -eq 0 ] && echo "pdsolve MPI: all checks passed"
exit "$failures"
