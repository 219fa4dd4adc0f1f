#!/usr/bin/env bash
# Graceful stops of pdsolve (docs/pdsolve.md "Stopping and continuing"): a run stopped by
# SIGTERM or SIGINT exits 3, leaves its checkpoint and no output, temporary or final, and the
# command it prints continues it to the uninterrupted result bit for bit; --checkpoint-every
# and --output-every act at their own step intervals, not only where a history row falls; a
# SIGKILLed run restarts from its last checkpoint to the same result, over the stale
# temporary file it left; --continue starts over or goes on as the files say.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pdsolve"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }
if ! command -v h5diff >/dev/null; then
  echo "SKIP: h5diff (hdf5-tools) not installed"
  exit 0
fi

# The cylinder of tests/cli/pdsolve.sh, run to a fixed strain (about 2000 steps, 1-2 s).
# Neither the frame interval (150) nor the checkpoint intervals (70, 130) are multiples of the
# history's (20).
cylinder_sample
solve=("$bin" sample.h5 --strain-rate 20 --max-strain 0.008 --stop-after-peak 0 --history-every 20
       --output-every 150 --threads 2 -q)
run "${solve[@]}" -o ref.h5

frame_steps() {  # frame_steps FILE: the step of each frame, one a line
  local k
  for k in $(h5ls "$1/frames" | awk '{print $1}' | sort -n); do
    h5dump -a "/frames/$k/step" "$1" | awk '/\(0\)/{print $2}'
  done
}
ckpt_step() { h5dump -d /state/u8/step "$1" | awk '/\(0\)/{print $2}'; }

# Frames every 150 steps (before: only at steps that were also history rows, every 300), the
# last step, and the frame at the peak (the /history row of the highest stress).
last="$(h5dump -a /history/steps ref.h5 | awk '/\(0\)/{print $2}')"
col() { h5dump -d "/history/$2" -y -w 0 "$1" | sed -n '/DATA {/,/}/p' | tr -s ', ' '\n' | grep -E '^[-+]?[0-9]'; }
peak="$(paste <(col ref.h5 step) <(col ref.h5 stress) | sort -k2 -g | tail -1 | cut -f1)"
want="$( (seq 0 150 "$last"; echo "$last"; echo "${peak%.*}") | sort -n | uniq)"
[ "$(frame_steps ref.h5)" = "$want" ] || fail "frame steps $(frame_steps ref.h5 | tr '\n' ' '), expected $(echo $want)"

# SIGTERM: the run finishes its step, checkpoints, removes its temporary output, exits 3 and
# says how to continue; that command gives the uninterrupted result.
signal_after TERM t.h5.ckpt.h5 t.log "${solve[@]}" -o t.h5 --checkpoint-every 70
rc=$?
[ "$rc" -ne 124 ] || fail "SIGTERM run: no checkpoint appeared"
[ "$rc" -eq 3 ] || fail "SIGTERM: exit status $rc, expected 3 ($(cat t.log))"
[ ! -e t.h5.tmp ] || fail "SIGTERM: the temporary output t.h5.tmp was left behind"
[ ! -e t.h5 ] || fail "SIGTERM: t.h5 was written by a stopped run"
[ -f t.h5.ckpt.h5 ] || fail "SIGTERM: no checkpoint t.h5.ckpt.h5 left to continue from"
stopped="$(ckpt_step t.h5.ckpt.h5)"
[ "${stopped:-0}" -gt 0 ] && [ "$stopped" -lt "$last" ] || fail "SIGTERM: checkpoint at step '$stopped'"
again="$(grep -o 'pdsolve --restart .*' t.log)"
[ -n "$again" ] || fail "SIGTERM: no 'pdsolve --restart' command printed: $(cat t.log)"
# shellcheck disable=SC2086
run "$bindir"/$again -q
same ref.h5 t.h5 "stopped by SIGTERM at step $stopped and continued"
[ ! -e t.h5.ckpt.h5 ] || fail "the checkpoint was not removed after the continued run finished"

# SIGINT, continued by the same command line with --continue.
"${solve[@]}" -o i.h5 >i.log 2>&1 &
pid=$!
# The run's only checkpoint is the stop's: wait for its first frames instead.
wait_for i.h5.tmp || fail "SIGINT run: no output started"
sleep 0.3
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 3 ] || fail "SIGINT: exit status $rc, expected 3 ($(cat i.log))"
grep -q "stopped by SIGINT" i.log || fail "SIGINT: no stop message: $(cat i.log)"
[ ! -e i.h5.tmp ] || fail "SIGINT: the temporary output i.h5.tmp was left behind"
run "${solve[@]}" -o i.h5 --continue
same ref.h5 i.h5 "stopped by SIGINT and continued with --continue"

# --checkpoint-every 130: checkpoints at multiples of 130; SIGKILL (nothing runs) leaves a
# stale k.h5.tmp, which the restart from the last checkpoint replaces.
signal_after KILL k.h5.ckpt.h5 k.log "${solve[@]}" -o k.h5 --checkpoint-every 130 --keep-checkpoint
[ $? -ne 124 ] || fail "SIGKILL run: no checkpoint appeared"
[ ! -e k.h5 ] || fail "SIGKILL: the run finished before the kill; the test proves nothing"
[ -e k.h5.tmp ] || fail "SIGKILL: no stale k.h5.tmp (the test expects one)"
at="$(ckpt_step k.h5.ckpt.h5)"
[ "${at:-0}" -gt 0 ] && [ $((at % 130)) -eq 0 ] || fail "--checkpoint-every 130 wrote a checkpoint at step '$at'"
run "$bin" --restart k.h5.ckpt.h5 -o k.h5 -q --threads 2
[ ! -e k.h5.tmp ] || fail "the restart left the stale k.h5.tmp"
same ref.h5 k.h5 "SIGKILLed after the checkpoint at step $at and restarted"

# A stale temporary output is replaced by a new run too.
echo "left by a killed run" >f.h5.tmp
run "${solve[@]}" -o f.h5
[ ! -e f.h5.tmp ] || fail "a new run left the stale f.h5.tmp"
same ref.h5 f.h5 "a run over a stale f.h5.tmp"

# adr (elastic, so that it reaches load step 6 in a second): a checkpoint at load step 3 of 6
# with a row every 2; the restart keeps the row at load
# step 4.
adr=("$bin" sample.h5 --integrator adr --adr-strain-increment 2e-4 --max-strain 0.0012 --no-damage --history-every 2 -q)
run "${adr[@]}" -o a1.h5
run "${adr[@]}" -o a2.h5 --checkpoint-every 3 --keep-checkpoint --checkpoint ack.h5
[ -f ack.h5 ] || fail "adr: --checkpoint-every 3 with rows every 2 load steps wrote no checkpoint"
run "$bin" --restart ack.h5 -o a3.h5 -q
same a1.h5 a3.h5 "adr restarted from the checkpoint at load step 3"

# --continue: no checkpoint → a new run; a checkpoint of other physics → refused, named.
rm -f c.h5*
run "${solve[@]}" -o c.h5 --continue --checkpoint-every 500 --keep-checkpoint
same ref.h5 c.h5 "--continue without a checkpoint"
rm -f c.h5
expect 1 "other options (strain_rate" -- sample.h5 --strain-rate 10 --continue --checkpoint c.h5.ckpt.h5

[ "$failures" -eq 0 ] && echo "pdsolve graceful stops: all checks passed"
exit "$failures"
