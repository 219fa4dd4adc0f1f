#!/usr/bin/env bash
# The input rules every tool shares (tools/common/cli.hpp, README "Tools"): one exit status
# rule — 0 success, 1 bad input (a missing input or --config file among them), 2 bad usage (an
# unknown option, a --config key no option has, a --config line that is not KEY = VALUE) — each
# with a message naming the problem; and data/configs/smoke-rocks.toml, run with --config.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
src="${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}"
bin="$bindir/rockgen"
source "$src/tests/support/cli_common.sh"

printf 'bogus-key = 3\n' > bogus.toml
printf 'this is [not toml\n' > nottoml.toml
printf '# a comment\nquiet = true\n' > good.toml

# run_tool STATUS NEEDLE TOOL ARGS...: TOOL's exit status and stderr (case-insensitive).
run_tool() {
  local status="$1" needle="$2" tool="$3"
  shift 3
  "$bindir/$tool" "$@" >out.txt 2>err.txt
  local rc=$?
  [ "$rc" -eq "$status" ] || fail "$tool $* exited $rc, expected $status ($(cat err.txt))"
  grep -qi -- "$needle" err.txt || fail "$tool $*: stderr lacks '$needle': $(cat err.txt)"
}

for tool in rockgen mesh2points pack cement pdsolve postproc; do
  # An input file (for rockgen: the --from-sh file) that does not exist: bad input.
  case "$tool" in
    rockgen) missing=(--from-sh missing.dat -o out.stl) ;;
    postproc) missing=(missing.h5 -o report) ;;
    *) missing=(missing.h5 -o out.h5) ;;
  esac
  run_tool 1 "missing" "$tool" "${missing[@]}"
  run_tool 2 "" "$tool" "${missing[@]}" --no-such-option
  # --config: an unknown key and a line that is not TOML name the file and the key or line.
  run_tool 2 "bogus.toml: line 1: unknown key 'bogus-key'" "$tool" "${missing[@]}" --config bogus.toml
  run_tool 2 "nottoml.toml: line 1: 'this is \[not toml' is not KEY = VALUE" "$tool" "${missing[@]}" --config nottoml.toml
  run_tool 1 "absent.toml: no such file" "$tool" "${missing[@]}" --config absent.toml
  # A valid config reaches the input check (the same missing file: 1).
  run_tool 1 "missing" "$tool" "${missing[@]}" --config good.toml
done
[ ! -e report ] || fail "postproc left a report/ folder on bad input"

# A misspelt key gets the option it is near.
printf 'cuont = 3\n' > misspelt.toml
run_tool 2 "did you mean count" rockgen -o rocks --config misspelt.toml
[ ! -e rocks ] || fail "rockgen made rocks/ from a bad --config"

# The example config: the smoke rocks (7–10 mm), the command line winning over its count.
"$bindir/rockgen" --config "$src/data/configs/smoke-rocks.toml" -n 3 -o rocks -q ||
  fail "rockgen --config data/configs/smoke-rocks.toml exited $?"
[ "$(ls rocks/*.stl 2>/dev/null | wc -l)" -eq 3 ] || fail "expected 3 rocks (-n 3 over the file's 70): $(ls rocks)"
awk -F, 'NR > 1 && ($2 < 0.007 || $2 > 0.010) { bad = 1 } END { exit bad }' rocks/rocks.csv ||
  fail "rocks outside the config's 7-10 mm: $(cat rocks/rocks.csv)"

[ "$failures" -eq 0 ] && echo "input rules: all checks passed"
exit "$failures"
