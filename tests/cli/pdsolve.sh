#!/usr/bin/env bash
# pdsolve's command line end to end (DESIGN.md §2, §6): a small cement cylinder through
# rockgen → mesh2points → cement --scheme none → pdsolve; result file contents, XDMF sidecar,
# 1 vs 2 threads identical, restart from a checkpoint identical to the uninterrupted run, and
# bad input → exit 1 with a named error and no output left.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pdsolve"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }

# A 10 × 20 mm cement cylinder, lattice points 1.25 mm, horizon 3.75 mm, loaded fast.
run "$bindir/rockgen" --cylinder 0.01:0.02 -o cyl.stl
run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --material cement \
  --horizon 0.00375 -o cyl.h5 -q
run "$bindir/cement" cyl.h5 --platens rigid -o sample.h5 -q
solve=("$bindir/pdsolve" sample.h5 --strain-rate 20 --max-strain 0.004 --history-every 20
       --output-every 200 -q)
run "${solve[@]}" -o r1.h5 --threads 1
run "${solve[@]}" -o r2.h5 --threads 2 --checkpoint-every 400 --keep-checkpoint --checkpoint ck.h5
[ -f r1.xmf ] || fail "no XDMF sidecar r1.xmf"
[ -f ck.h5 ] || fail "no checkpoint ck.h5 kept"
[ ! -e r1.h5.ckpt.h5 ] || fail "the default checkpoint was not removed after a finished run"

if command -v h5diff >/dev/null; then
  # Identical physics for 1 and 2 threads, and for a run restarted from its checkpoint.
  run "$bindir/pdsolve" --restart ck.h5 -o r3.h5 -q --threads 2
  cols="$(h5ls r1.h5/history | awk '{print $1}')"
  [ -n "$cols" ] || fail "r1.h5 has no /history columns"
  for c in $cols; do
    h5diff r1.h5 r2.h5 "/history/$c" "/history/$c" >/dev/null || fail "/history/$c differs for 1 and 2 threads"
    h5diff r2.h5 r3.h5 "/history/$c" "/history/$c" >/dev/null || fail "/history/$c differs after restart"
  done
  h5diff r1.h5 r2.h5 /frames /frames >/dev/null || fail "/frames differ for 1 and 2 threads"
  h5diff r2.h5 r3.h5 /frames /frames >/dev/null || fail "/frames differ after restart"
  for a in points bonds steps loop_wall_time bond_updates_per_second peak_memory; do
    h5dump -a "/history/$a" r1.h5 >/dev/null 2>&1 || fail "summary attribute /history@$a missing"
  done
  h5dump -a /stage r1.h5 | grep -q '"result"' || fail "r1.h5 stage is not result"
  h5dump -a /history/loop_time_bonds r1.h5 >/dev/null 2>&1 || fail "summary attribute /history@loop_time_bonds missing"

  # The quasi-static path (--integrator adr): identical for 1 and 2 threads and after a
  # restart from a checkpoint between load steps.
  adr=("$bindir/pdsolve" sample.h5 --integrator adr --adr-strain-increment 2e-4 --max-strain 0.0008 -q)
  run "${adr[@]}" -o a1.h5 --threads 1
  run "${adr[@]}" -o a2.h5 --threads 2 --checkpoint-every 2 --keep-checkpoint --checkpoint ack.h5
  run "$bindir/pdsolve" --restart ack.h5 -o a3.h5 -q --threads 2
  for c in $(h5ls a1.h5/history | awk '{print $1}'); do
    h5diff a1.h5 a2.h5 "/history/$c" "/history/$c" >/dev/null || fail "adr: /history/$c differs for 1 and 2 threads"
    h5diff a2.h5 a3.h5 "/history/$c" "/history/$c" >/dev/null || fail "adr: /history/$c differs after restart"
  done
  h5dump -a /history/adr_load_steps a1.h5 >/dev/null 2>&1 || fail "summary attribute /history@adr_load_steps missing"

  # Mass scaling: the rigid platens' penalty would cut the step below the bonds'; the points
  # on the platen faces get heavier instead, and the summary says so.
  "$bindir/pdsolve" sample.h5 --strain-rate 20 --max-strain 0.002 --mass-scaling 2.5e-7 --max-added-mass 1 \
    -o m1.h5 >mlog.txt 2>&1 || fail "mass-scaled run exited $?: $(tail -3 mlog.txt)"
  grep -q "mass scaling made [0-9]* points heavier" mlog.txt || fail "no mass-scaling line in the summary"
  n="$(h5dump -a /history/mass_scaled_points m1.h5 | awk '/\(0\)/{print $2}')"
  [ "${n%%.*}" -gt 0 ] 2>/dev/null || fail "/history@mass_scaled_points is '$n', expected > 0"

  # A frame at the peak (the /history row of the highest stress) whatever the frame interval:
  # here the interval leaves only the first and the last frame, and the run stops post-peak.
  # The frames stay in step order, and the run is the same on 2 threads and restarted from a
  # checkpoint taken before the peak (the cached frame travels in the checkpoint).
  pk=("$bindir/pdsolve" sample.h5 --strain-rate 20 --max-strain 0.01 --history-every 20 --output-every 100000 -q)
  run "${pk[@]}" -o p1.h5 --threads 1
  run "${pk[@]}" -o p2.h5 --threads 2 --checkpoint-every 400 --keep-checkpoint --checkpoint pck.h5
  run "$bindir/pdsolve" --restart pck.h5 -o p3.h5 -q --threads 1
  same p1.h5 p2.h5 "the peak frame on 1 and 2 threads"
  same p1.h5 p3.h5 "the peak frame after a restart from before the peak"
  # The rate schedule (--fast-loading, docs/solver.md §6): 1 and 2 threads identical, and a
  # restart from a checkpoint before the slow-down (step 100: it starts at step 153 here) and
  # from one after it (step 900) gives the uninterrupted run; fewer steps than the plain run.
  fast=("${solve[@]}" --fast-loading 4 --slow-down-time 2e-5)
  run "${fast[@]}" -o s1.h5 --threads 1
  run "${fast[@]}" -o s2.h5 --threads 2 --checkpoint-every 900 --keep-checkpoint --checkpoint sck.h5
  run "${fast[@]}" -o s0.h5 --threads 1 --steps 120 --checkpoint-every 100 --keep-checkpoint --checkpoint sck0.h5
  slowed() { h5dump -d /state/f8/slowed_at "$1" | sed -n 's/.*(0): *//p'; }
  [ "$(slowed sck0.h5)" = inf ] || fail "the checkpoint at step 100 is after the slow-down ($(slowed sck0.h5))"
  awk -v t="$(slowed sck.h5)" 'BEGIN { exit !(t + 0 > 0) }' || fail "the checkpoint at step 900 has no slow-down ($(slowed sck.h5))"
  run "$bindir/pdsolve" --restart sck.h5 -o s3.h5 -q --threads 1
  run "$bindir/pdsolve" --restart sck0.h5 -o s4.h5 -q --threads 2 --steps 0
  same s1.h5 s2.h5 "rate schedule, 1 and 2 threads"
  same s1.h5 s3.h5 "rate schedule, restarted after the slow-down"
  same s1.h5 s4.h5 "rate schedule, restarted before the slow-down"
  attr() { h5dump -a "/history/$2" "$1" | sed -n 's/.*(0): *//p'; }
  awk -v a="$(attr s1.h5 steps)" -v b="$(attr r1.h5 steps)" 'BEGIN { exit !(a + 0 > 0 && a + 0 < b + 0) }' ||
    fail "the rate schedule took $(attr s1.h5 steps) steps, the plain run $(attr r1.h5 steps)"
  col() { h5dump -d "/history/$2" -y -w 0 "$1" | sed -n '/DATA {/,/}/p' | tr -s ', ' '\n' | grep -E '^[-+]?[0-9]'; }
  peak="$(paste <(col p1.h5 step) <(col p1.h5 stress) | sort -k2 -g | tail -1 | cut -f1)"
  steps="$(for g in $(h5ls p1.h5/frames | awk '{print $1}' | sort -n); do
    h5dump -a "/frames/$g/step" p1.h5 | sed -n 's/.*(0): *//p'; done | tr '\n' ' ')"
  case " $steps" in *" ${peak%.*} "*) ;; *) fail "no frame at the peak step $peak (frames at steps $steps)" ;; esac
  [ "$(echo "$steps" | wc -w)" -eq 3 ] || fail "expected frames at 0, the peak and the end, got steps $steps"
  [ "$(echo "$steps" | tr ' ' '\n' | sed '/^$/d' | sort -n | tr '\n' ' ')" = "$steps" ] ||
    fail "the frames are not in step order: $steps"
  # The measured bond step bound (--bond-step-bound measured, docs/solver.md §5): 1 and 2
  # threads identical, a restart identical (the probe runs again on the fresh model), a longer
  # step than the PD estimate's and so fewer steps.
  meas=("${solve[@]}" --bond-step-bound measured)
  run "${meas[@]}" -o m1.h5 --threads 1
  run "${meas[@]}" -o m2.h5 --threads 2 --checkpoint-every 300 --keep-checkpoint --checkpoint mck.h5
  run "$bindir/pdsolve" --restart mck.h5 -o m3.h5 -q --threads 1
  same m1.h5 m2.h5 "measured step bound, 1 and 2 threads"
  same m1.h5 m3.h5 "measured step bound, restarted"
  awk -v a="$(attr m1.h5 time_step)" -v b="$(attr r1.h5 time_step)" -v n="$(attr m1.h5 steps)" -v m="$(attr r1.h5 steps)" \
    'BEGIN { exit !(a + 0 > b + 0 && n + 0 < m + 0) }' ||
    fail "the measured bound's step $(attr m1.h5 time_step) s ($(attr m1.h5 steps) steps) is not above the estimate's $(attr r1.h5 time_step) s ($(attr r1.h5 steps) steps)"
fi

expect 1 "run cement first" -- cyl.h5
expect 1 "strain-rate" -- sample.h5 --strain-rate -1
expect 1 "strain-rate" -- sample.h5 --strain-rate nan
expect 1 "did you mean 0.01" -- sample.h5 --horizon 10
expect 1 "did you mean 0.003" -- sample.h5 --contact-radius 3
expect 1 "positive length" -- sample.h5 --horizon -0.01
expect 1 "not a checkpoint" -- --restart r1.h5
run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --horizon 0.001 -o thin.h5 -q
run "$bindir/cement" thin.h5 --platens rigid -o thin_sample.h5 -q
expect 1 "point spacing" -- thin_sample.h5
expect 2 "" -- sample.h5 --influence sideways
expect 1 "give off, bonds, or a target" -- sample.h5 --mass-scaling fast
expect 1 "mass scaling sets" -- sample.h5 --mass-scaling bonds --time-step 1e-8
expect 1 "fast-loading" -- sample.h5 --fast-loading 0.5
expect 1 "rate schedule is for the explicit" -- sample.h5 --fast-loading 4 --integrator adr
expect 1 "does not combine with mass scaling" -- sample.h5 --bond-step-bound measured --mass-scaling bonds
expect 1 "explicit time step leaves nothing" -- sample.h5 --bond-step-bound measured --time-step 1e-8
expect 1 "measured bond step bound is for the explicit" -- sample.h5 --bond-step-bound measured --integrator adr

[ "$failures" -eq 0 ] && echo "pdsolve CLI: all checks passed"
exit "$failures"
