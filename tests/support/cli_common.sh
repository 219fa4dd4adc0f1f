# Sourced by the command-line tests (tests/cli/*.sh) after they set `bin` to the tool under
# test: a scratch folder (removed at exit) as the working directory, the failure counter,
# fail, expect and same.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect STATUS NEEDLE -- ARGS...: runs "$bin" ARGS -o out.h5 and checks the exit status, that
# stderr names the problem (NEEDLE, case-insensitive) and that no output, final or temporary,
# is left behind.
expect() {
  local status="$1" needle="$2" name
  name="$(basename "$bin")"
  shift 3
  rm -f out.h5 out.h5.tmp
  "$bin" "$@" -o out.h5 >out.txt 2>err.txt
  local rc=$?
  [ "$rc" -eq "$status" ] || fail "$name $* exited $rc, expected $status ($(cat err.txt))"
  grep -qi -- "$needle" err.txt || fail "$name $*: stderr lacks '$needle': $(cat err.txt)"
  [ ! -e out.h5 ] && [ ! -e out.h5.tmp ] || fail "$name $*: left an output file behind"
}

# same A B WHAT: pdsolve results A and B identical bit for bit in every /history column, their
# /frames and /points (h5diff); a difference is a failure naming WHAT and the dataset.
same() {
  local c
  for c in $(h5ls "$1/history" | awk '{print $1}'); do
    h5diff "$1" "$2" "/history/$c" "/history/$c" >/dev/null || fail "$3: /history/$c differs"
  done
  h5diff "$1" "$2" /frames /frames >/dev/null || fail "$3: /frames differ"
  h5diff "$1" "$2" /points /points >/dev/null || fail "$3: /points differ"
}

# cylinder_sample: the 10 × 20 mm cement cylinder of the pdsolve tests (lattice 1.25 mm,
# horizon 3.75 mm, 832 points) between rigid platens, as sample.h5; needs `bindir` and `run`.
cylinder_sample() {
  run "$bindir/rockgen" --cylinder 0.01:0.02 -o cyl.stl
  run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --material cement \
    --horizon 0.00375 -o cyl.h5 -q
  run "$bindir/cement" cyl.h5 --platens rigid -o sample.h5 -q
}

# test_packing: prints the path of the paper-sized test packing of tests/pd
# (test_cement_packing.hpp), which test_pd makes once per build tree; needs `bindir`.
test_packing() {
  local packing="$bindir/../tests/cement_packing/packing.h5"
  if [ ! -e "$packing" ]; then
    "$bindir/../tests/test_pd" --gtest_filter=CementPacking.FixtureIsPaperSized >/dev/null ||
      { echo "FAIL: test_pd could not make the test packing" >&2; return 1; }
  fi
  echo "$packing"
}

# wait_for FILE: returns once FILE exists, or with status 1 after 20 s.
wait_for() {
  local k
  for k in $(seq 400); do [ -e "$1" ] && return 0; sleep 0.05; done
  return 1
}

# signal_after SIGNAL FILE LOG CMD...: runs CMD in the background (its output in LOG), sends it
# SIGNAL (TERM, INT, KILL) once FILE exists, and returns CMD's exit status; 124 where FILE did
# not appear within 20 s (CMD is then killed).
signal_after() {
  local sig="$1" file="$2" log="$3" pid
  shift 3
  "$@" >"$log" 2>&1 &
  pid=$!
  if ! wait_for "$file"; then
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    return 124
  fi
  kill "-$sig" "$pid"
  wait "$pid" 2>/dev/null
}
