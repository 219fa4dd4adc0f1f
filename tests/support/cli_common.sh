# Sourced by the command-line tests (tests/cli/*.sh) after they set `bin` to the tool under
# test: a scratch folder (removed at exit) as the working directory, the failure counter,
# fail, and expect.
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
