#!/usr/bin/env bash
# pdsolve's default frames (docs/pdsolve.md "Frames", pd/frame_schedule.hpp): a run that stops
# at a small fraction of --max-strain keeps 17-32 frames at equal steps over the steps it
# reached (the interval doubling from the history's, every other frame dropped), plus the
# frame at the peak row and the last step's; result.xmf lists just those; a restart from a
# checkpoint, and a SIGTERM continued with --continue, give the uninterrupted result bit for
# bit, frame list included; and the file holds no space of the dropped frames: it is the size
# of a run that wrote the kept frames only (--output-every at the final interval).
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pdsolve"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }
if ! command -v h5diff >/dev/null; then
  echo "SKIP: h5diff (hdf5-tools) not installed"
  exit 0
fi

# The cylinder of tests/cli/pdsolve_stop.sh (832 points); loaded to --max-strain 0.2 it stops
# post-peak at 0.34 % strain (step 1174, about a second): before, its frames were spread over
# 0.2 and it kept 3 (step 0, the peak, the last step).
cylinder_sample
# A history row every 5 steps: the first frame interval, doubled three times by the end.
solve=("$bin" sample.h5 --strain-rate 20 --max-strain 0.2 --history-every 5 --threads 2 -q)
run "${solve[@]}" -o a.h5

frame_steps() {  # frame_steps FILE: the step of each frame, in frame order, one a line
  local k n
  n="$(h5ls "$1/frames" | wc -l)"
  for ((k = 0; k < n; ++k)); do h5dump -a "/frames/$k/step" "$1" | awk '/\(0\)/{print $2}'; done
}
attr() { h5dump -a "$2" "$1" | awk '/\(0\)/{print $2}'; }
data() { h5dump -d "$2" -y -w 0 "$1" | sed -n '/DATA {/,/}/p' | tr -s ', ' '\n' | grep -E '^[-+]?[0-9]'; }
col() { data "$1" "/history/$2"; }

peak_step() {  # peak_step FILE: the step of the /history row of the highest stress
  local p
  p="$(paste <(col "$1" step) <(col "$1" stress) | sort -k2 -g | tail -1 | cut -f1)"
  echo "${p%.*}"
}
expected_frames() {  # expected_frames FILE I: 0, I, 2I, ... before the last step, the peak row's, the last
  local last
  last="$(attr "$1" /history/steps)"
  (seq 0 "$2" $((last - 1)); peak_step "$1"; echo "$last") | sort -n | uniq
}

last="$(attr a.h5 /history/steps)"
strain="$(col a.h5 strain | tail -1)"
awk -v e="$strain" 'BEGIN { exit !(e > 0 && e < 0.05 * 0.2) }' ||
  fail "the run reached strain $strain: not a small fraction of --max-strain 0.2, the test proves little"
steps="$(frame_steps a.h5)"
# The frames are 0, i, 2i, ... up to the last step (17 to 32 of them, i a power of 2 times
# the history interval 5, at least one doubling), the peak row's and the last step's.
i="$(echo "$steps" | sed -n 2p)"
n=$(((last - 1) / i + 1))
[ "$n" -ge 17 ] && [ "$n" -le 32 ] || fail "$n evenly spread frames (interval $i), expected 17-32: $(echo $steps)"
awk -v i="$i" 'BEGIN { q = i / 5; while (q > 1 && q % 2 == 0) q /= 2; exit !(q == 1 && i >= 10) }' ||
  fail "frame interval $i is not 5 x 2^j with j >= 1 (no frame was dropped?)"
want="$(expected_frames a.h5 "$i")"
[ "$steps" = "$want" ] || fail "frame steps $(echo $steps), expected $(echo $want)"

# pdsolve's sidecar lists the frames the file holds, no dropped one.
frames="$(echo "$steps" | wc -l)"
grids="$(grep -c '<Grid Name=' a.xmf)"
[ "$grids" -eq $((frames + 1)) ] || fail "a.xmf has $grids grids, expected $frames frames + the collection"
grep -q "/frames/$((frames - 1))/damage" a.xmf && ! grep -q "/frames/$frames/" a.xmf ||
  fail "a.xmf does not list frames 0..$((frames - 1)) exactly"

# The file size: a run writing only the kept frames (every i steps, the same frames bit for
# bit) is no smaller; the copy packs the metadata a little tighter. Measured (affine default):
# 2,300,501 bytes against 2,309,238; without the copy after each thinning 2,396,784, as HDF5
# reused most of the freed space for the frames after the last thinning, at step 640.
run "${solve[@]}" --output-every "$i" -o direct.h5
[ "$(frame_steps direct.h5)" = "$steps" ] || fail "--output-every $i wrote frames $(frame_steps direct.h5 | tr '\n' ' ')"
h5diff a.h5 direct.h5 /frames /frames >/dev/null || fail "--output-every $i: /frames differ from the adaptive run's"
size() { stat -c %s "$1"; }
no_larger() {  # no_larger A B: A is at most 1 % larger than B
  awk -v a="$(size "$1")" -v b="$(size "$2")" 'BEGIN { exit !(a <= 1.01 * b) }' ||
    fail "$1 is $(size "$1") bytes, $2 with the same frames $(size "$2"): dropped frames kept their space?"
}
no_larger a.h5 direct.h5

# A run stopped by --steps 650, just after the doubling at step 640 dropped 16 frames, and its
# checkpoint at step 600 (interval 20, 31 frames). The run's file against one writing only its
# frames (measured: 1,338,546 bytes against 1,346,986; without the copies 2,390,182). The
# restart, across the doubling: the schedule in the checkpoint's /state, the result the
# uninterrupted one's, its file the same size (the restart leaves out the checkpoint's /state).
run "${solve[@]}" --steps 650 --checkpoint-every 600 --keep-checkpoint --checkpoint ck.h5 -o part.h5
run "${solve[@]}" --steps 650 --output-every 40 -o part_direct.h5
[ "$(frame_steps part.h5)" = "$(expected_frames part.h5 40)" ] ||
  fail "--steps 650: frames $(frame_steps part.h5 | tr '\n' ' '), expected $(expected_frames part.h5 40 | tr '\n' ' ')"
h5diff part.h5 part_direct.h5 /frames /frames >/dev/null || fail "--steps 650: /frames differ from --output-every 40's"
no_larger part.h5 part_direct.h5
[ "$(data ck.h5 /state/u8/frame_interval)" = 20 ] || fail "checkpoint at step 600: frame interval $(data ck.h5 /state/u8/frame_interval), expected 20"
clocks="$(data ck.h5 /state/u8/frame_clocks)"
[ "$(echo $clocks)" = "$(echo $(seq 0 20 600))" ] || fail "checkpoint frame clocks $(echo $clocks)"
[ "$(frame_steps ck.h5 | tr '\n' ' ')" = "$(seq 0 20 600 | tr '\n' ' ')" ] || fail "checkpoint frames $(frame_steps ck.h5 | tr '\n' ' ')"
run "$bin" --restart ck.h5 --steps 0 -o b.h5 -q --threads 1
same a.h5 b.h5 "restarted from the checkpoint at step 600 (1 thread, the first run 2)"
[ "$(frame_steps b.h5)" = "$steps" ] || fail "the restarted run's frames $(frame_steps b.h5 | tr '\n' ' ')"
awk -v a="$(size a.h5)" -v b="$(size b.h5)" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 0.01 * a) }' ||
  fail "the restarted b.h5 is $(size b.h5) bytes, the uninterrupted a.h5 $(size a.h5)"

# SIGTERM wherever it lands, then the same command line with --continue.
signal_after TERM t.h5.ckpt.h5 t.log "${solve[@]}" -o t.h5 --checkpoint-every 70
rc=$?
[ "$rc" -eq 3 ] || fail "SIGTERM: exit status $rc, expected 3 (124: no checkpoint; 0: finished first): $(cat t.log)"
run "${solve[@]}" -o t.h5 --checkpoint-every 70 --continue
same a.h5 t.h5 "stopped by SIGTERM and continued with --continue"
[ "$(frame_steps t.h5)" = "$steps" ] || fail "the continued run's frames $(frame_steps t.h5 | tr '\n' ' ')"

[ "$failures" -eq 0 ] && echo "pdsolve frames: all checks passed"
exit "$failures"
