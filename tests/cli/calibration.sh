#!/usr/bin/env bash
# A calibration belongs to its resolution and model (issue 18): the pipelines use the committed
# calibration of their (spacing, horizon, rate, cylinder, method, surface correction), make a new one for another
# resolution instead of reusing it, and refuse a calibration file made for another one.
# shellcheck source=pipeline_common.bash
source "$(dirname "${BASH_SOURCE[0]}")/pipeline_common.bash"
mk=(make -C "$root/pipelines" BIN="$bindir" OUT="$work/out")
key="h0.0033-d0.01-r1-s0.05x0.1-lattice-affine"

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
grep -q -- "--surface-correction affine" "$work/default.log" || fail "the cylinders do not run the affine model"
# The model is part of the key: plain LPS takes its own committed calibration, never the affine one.
none_sc="$(sed -n 's/^CEMENT_SC := //p' "$root/data/calibration/cement-${key%-affine}-none.mk")"
[ "$none_sc" != "$cement_sc" ] || fail "the plain-LPS and affine calibrations hold the same s_c"
"${mk[@]}" -n cylinder SURFACE_CORRECTION=none > "$work/none.log" 2>&1 || fail "make -n cylinder SURFACE_CORRECTION=none failed"
grep -A1 -- "--material cement" "$work/none.log" | grep -q -- "--critical-stretch $none_sc " ||
  fail "SURFACE_CORRECTION=none does not use the plain-LPS calibration $none_sc"
grep -q -- "--surface-correction none" "$work/none.log" || fail "SURFACE_CORRECTION=none does not reach pdsolve"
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
grep -E -q "calibrate.sh $work/out/calibration/(cement|rock)-h0.005-d0.01-r1-s0.05x0.1-lattice-affine.mk" "$work/other.log" ||
  fail "no calibration was attempted for SPACING=0.005: $(tail -3 "$work/other.log")"

# A calibration file for another resolution under this one's name is refused, naming both.
mkdir -p "$work/out/calibration"
sed "s/^CEMENT_SC_KEY := .*/CEMENT_SC_KEY := h0.005-d0.01-r1-s0.05x0.1-lattice-affine/" \
  "$root/data/calibration/cement-$key.mk" > "$work/out/calibration/cement-$key.mk"
"${mk[@]}" -n cylinder > "$work/stale.log" 2>&1 && fail "a stale calibration was used"
grep -q "is a calibration for 'h0.005-d0.01-r1-s0.05x0.1-lattice-affine', not for this run's $key" "$work/stale.log" ||
  fail "the stale calibration's message: $(tail -2 "$work/stale.log")"
# The search itself, on tools whose cylinder has UCS = 1.2e11 × s_c + OFFSET (a known root):
# START and its proportional step find a law through the origin in two runs; with an offset
# the bracket is widened and regula falsi (exact on a line) finishes it.
law="$work/law-bin"
mkdir -p "$law"
cat > "$law/rockgen" <<'TOOL'
#!/bin/sh
while [ $# -gt 0 ]; do [ "$1" = -o ] && touch "$2"; shift; done
TOOL
cat > "$law/mesh2points" <<'TOOL'
#!/bin/sh
while [ $# -gt 0 ]; do case "$1" in --critical-stretch) s="$2" ;; -o) o="$2" ;; esac; shift; done
echo "$s" > "$o"
TOOL
for t in cement pdsolve; do cat > "$law/$t" <<'TOOL'
#!/bin/sh
i="$1"; while [ $# -gt 0 ]; do [ "$1" = -o ] && o="$2"; shift; done
cp "$i" "$o"
TOOL
done
cat > "$law/postproc" <<'TOOL'
#!/bin/sh
i="$1"; while [ $# -gt 0 ]; do [ "$1" = -o ] && o="$2"; shift; done
mkdir -p "$o"
awk -v off="${LAW_OFFSET:-0}" '{ printf "file,scheme,cement_fraction,ucs_pa,youngs_modulus_pa\nc,none,0,%.10g,2e10\n", 1.2e11 * $1 + off }' "$i" > "$o/summary.csv"
TOOL
chmod +x "$law"/*
cal() { BIN="$law" MATERIAL=cement KEY=k "$root/pipelines/calibrate.sh" "$1" 2> "$1.log"; }
START=1e-3 cal "$work/prop.mk" || fail "calibrate.sh with START failed: $(tail -2 "$work/prop.mk.log")"
[ "$(($(wc -l < "$work/prop.csv") - 1))" -eq 2 ] || fail "START on a proportional law took $(($(wc -l < "$work/prop.csv") - 1)) runs, expected 2"
grep -q "^CEMENT_SC := 0.000708333$" "$work/prop.mk" || fail "START: $(grep '^CEMENT_SC :=' "$work/prop.mk"), expected 85e6/1.2e11"
# A START already within TOL is the answer: one run, one row.
START=7.1e-4 cal "$work/hit.mk" || fail "calibrate.sh with START at the answer failed: $(tail -2 "$work/hit.mk.log")"
[ "$(($(wc -l < "$work/hit.csv") - 1))" -eq 1 ] || fail "START within TOL: $(($(wc -l < "$work/hit.csv") - 1)) rows, expected 1"
grep -q "^CEMENT_SC := 7.1e-4$" "$work/hit.mk" || fail "START within TOL: $(grep '^CEMENT_SC :=' "$work/hit.mk"), expected 7.1e-4"
LAW_OFFSET=5e6 START=1e-3 cal "$work/off.mk" || fail "calibrate.sh with an offset failed: $(tail -2 "$work/off.mk.log")"
awk '/^CEMENT_SC :=/ { s = $3; exit !(s > 6.5833e-4 && s < 6.75e-4) }' "$work/off.mk" ||
  fail "with an offset: $(grep '^CEMENT_SC :=' "$work/off.mk"), expected (85 ± 1) MPa → 6.667e-4 ± 8.3e-6"
LAW_OFFSET=5e6 cal "$work/bracket.mk" || fail "calibrate.sh from its bracket failed: $(tail -2 "$work/bracket.mk.log")"
awk '/^CEMENT_SC :=/ { s = $3; exit !(s > 6.5833e-4 && s < 6.75e-4) }' "$work/bracket.mk" ||
  fail "from the bracket: $(grep '^CEMENT_SC :=' "$work/bracket.mk"), expected 6.667e-4 ± 8.3e-6"

[ "$failures" -eq 0 ] && echo "calibration: all checks passed"
exit "$failures"
