#!/usr/bin/env bash
# A calibration belongs to its resolution (issue 18): the pipelines use the committed
# calibration of their (spacing, horizon, rate, cylinder, method), make a new one for another
# resolution instead of reusing it, and refuse a calibration file made for another one.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"
mk=(make -C "$root/pipelines" BIN="$bindir" OUT="$work/out")
key="h0.0033-d0.01-r1-s0.05x0.1-lattice"

# The default resolution: the committed values reach the cylinders' and the samples' commands.
cement_sc="$(sed -n 's/^CEMENT_SC := //p' "$root/data/calibration/cement-$key.mk")"
rock_sc="$(sed -n 's/^ROCK_SC := //p' "$root/data/calibration/rock-$key.mk")"
"${mk[@]}" -n cylinder > "$work/default.log" 2>&1 || fail "make -n cylinder: $(tail -3 "$work/default.log")"
# (make prints each recipe line as written, continuation lines apart)
grep -A1 -- "--material cement" "$work/default.log" | grep -q -- "--critical-stretch $cement_sc " ||
  fail "the cement cylinder does not use the committed s_c $cement_sc"
grep -A1 -- "--material rock" "$work/default.log" | grep -q -- "--critical-stretch $rock_sc " ||
  fail "the granite cylinder does not use the committed s_c $rock_sc"
grep -q "calibrate.sh" "$work/default.log" && fail "the default resolution recalibrated"
"${mk[@]}" -n "$work/out/samples/bonds/0.15/seed1/sample.h5" > "$work/sample.log" 2>&1
grep -q -- "--cement-critical-stretch $cement_sc --rock-critical-stretch $rock_sc" "$work/sample.log" ||
  fail "cement does not get both calibrated s_c: $(grep -m1 'cement ' "$work/sample.log")"

# Another spacing: a calibration of its own is made first (here with tools that fail at once,
# so the test only sees that it is attempted, under that spacing's name).
fake="$work/fake-bin"
mkdir -p "$fake"
for t in rockgen mesh2points cement pdsolve postproc; do printf '#!/bin/sh\nexit 1\n' > "$fake/$t"; chmod +x "$fake/$t"; done
make -C "$root/pipelines" BIN="$fake" OUT="$work/out" SPACING=0.005 cylinder > "$work/other.log" 2>&1 &&
  fail "a run at another spacing went on without a calibration"
grep -E -q "calibrate.sh $work/out/calibration/(cement|rock)-h0.005-d0.01-r1-s0.05x0.1-lattice.mk" "$work/other.log" ||
  fail "no calibration was attempted for SPACING=0.005: $(tail -3 "$work/other.log")"

# A calibration file for another resolution under this one's name is refused, naming both.
mkdir -p "$work/out/calibration"
sed "s/^CEMENT_SC_KEY := .*/CEMENT_SC_KEY := h0.005-d0.01-r1-s0.05x0.1-lattice/" \
  "$root/data/calibration/cement-$key.mk" > "$work/out/calibration/cement-$key.mk"
"${mk[@]}" -n cylinder > "$work/stale.log" 2>&1 && fail "a stale calibration was used"
grep -q "is a calibration for 'h0.005-d0.01-r1-s0.05x0.1-lattice', not for this run's $key" "$work/stale.log" ||
  fail "the stale calibration's message: $(tail -2 "$work/stale.log")"
[ "$failures" -eq 0 ] && echo "calibration: all checks passed"
exit "$failures"
