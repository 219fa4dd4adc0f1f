#!/usr/bin/env bash
# Calibrates the cement critical stretch s_c (paper §4.2): finds s_c such that the simulated
# UCS of the pure-cement cylinder (D 50 × H 100 mm, paper Table 2 properties) is the measured
# 85 MPa within ±TOL. The UCS of a brittle PD solid grows monotonically with s_c, so the root
# is bracketed in [LO, HI] and found by regula falsi with the Illinois modification (a
# bracketing method like bisection, with the bisection's guarantee but far fewer runs, since
# UCS is close to linear in s_c).
#
# usage: calibrate.sh OUTDIR   (variables from the environment, defaults below)
# writes OUTDIR/cement.mk ("CEMENT_SC := value", included by the sweeps) and
#        OUTDIR/iterations.csv (s_c, UCS, E of every run)
set -euo pipefail
out="${1:?usage: calibrate.sh OUTDIR}"
bin="${BIN:?BIN must point at the built tools}"
target="${TARGET_UCS:-85e6}"     # [Pa] paper §3: pure cement UCS
tol="${TOL:-1e6}"                # [Pa]
lo="${LO:-2e-4}"
hi="${HI:-4e-3}"
rate="${STRAIN_RATE:-2}"         # [1/s] must match the sweeps (see docs/pipelines.md)
spacing="${CYL_SPACING:-0.0033}" # [m]   must match the sweeps' cement spacing
size="${CYL_SIZE:-0.05:0.1}"
threads="${THREADS:-0}"
max_iter="${MAX_ITER:-12}"

mkdir -p "$out/runs"
[ -f "$out/runs/cylinder.stl" ] || "$bin/rockgen" --cylinder "$size" -o "$out/runs/cylinder.stl" -q
echo "s_c,ucs_pa,youngs_modulus_pa" > "$out/iterations.csv.tmp"

# ucs S → prints the UCS [Pa] of the cylinder with critical stretch S (and logs the run).
ucs() {
  local s="$1" d="$out/runs/sc-$1"
  mkdir -p "$d"
  if [ ! -f "$d/report/summary.csv" ]; then
    "$bin/mesh2points" "$out/runs/cylinder.stl" --method lattice --spacing "$spacing" \
      --material cement --critical-stretch "$s" -o "$d/cylinder.h5" -q --threads "$threads"
    "$bin/cement" "$d/cylinder.h5" --scheme none --platens rigid -o "$d/sample.h5" -q
    "$bin/pdsolve" "$d/sample.h5" -o "$d/result.h5" --strain-rate "$rate" --max-strain 0.02 \
      -q --threads "$threads"
    "$bin/postproc" "$d/result.h5" -o "$d/report" --no-plots -q
  fi
  local row
  row="$(sed -n 2p "$d/report/summary.csv")"
  local u e
  u="$(echo "$row" | cut -d, -f4)"
  e="$(echo "$row" | cut -d, -f5)"
  echo "$s,$u,$e" >> "$out/iterations.csv.tmp"
  echo "calibrate: s_c = $s -> UCS = $(awk -v u="$u" 'BEGIN{printf "%.3f", u/1e6}') MPa" >&2
  echo "$u"
}

f() { awk -v u="$1" -v t="$target" 'BEGIN{printf "%.17g", u - t}'; }
fl="$(f "$(ucs "$lo")")"
fh="$(f "$(ucs "$hi")")"
if awk -v a="$fl" -v b="$fh" 'BEGIN{exit !(a * b > 0)}'; then
  echo "calibrate: UCS(LO=$lo) and UCS(HI=$hi) lie on the same side of $target Pa: widen LO/HI" >&2
  exit 1
fi
side=0
best=""
for ((k = 0; k < max_iter; ++k)); do
  # Regula falsi point; Illinois: halve the stale end's residual when one end repeats.
  s="$(awk -v a="$lo" -v b="$hi" -v fa="$fl" -v fb="$fh" 'BEGIN{printf "%.6g", b - fb * (b - a) / (fb - fa)}')"
  fs="$(f "$(ucs "$s")")"
  if awk -v r="$fs" -v t="$tol" 'BEGIN{exit !(r < t && r > -t)}'; then
    best="$s"
    break
  fi
  if awk -v a="$fs" -v b="$fh" 'BEGIN{exit !(a * b > 0)}'; then
    hi="$s"; fh="$fs"
    [ "$side" -eq 1 ] && fl="$(awk -v x="$fl" 'BEGIN{printf "%.17g", x / 2}')"
    side=1
  else
    lo="$s"; fl="$fs"
    [ "$side" -eq -1 ] && fh="$(awk -v x="$fh" 'BEGIN{printf "%.17g", x / 2}')"
    side=-1
  fi
done
mv "$out/iterations.csv.tmp" "$out/iterations.csv"
if [ -z "$best" ]; then
  echo "calibrate: no s_c within ±$tol Pa of $target Pa after $max_iter runs (see $out/iterations.csv)" >&2
  exit 1
fi
{
  echo "# Cement critical stretch calibrated by pipelines/calibrate.sh on $(date -u +%F):"
  echo "# pure-cement cylinder $size m, lattice spacing $spacing m, strain rate $rate 1/s,"
  echo "# target UCS $target Pa ± $tol Pa (runs: iterations.csv)."
  echo "CEMENT_SC := $best"
} > "$out/cement.mk.tmp"
mv "$out/cement.mk.tmp" "$out/cement.mk"
echo "calibrate: CEMENT_SC = $best -> $out/cement.mk" >&2
