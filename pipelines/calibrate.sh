#!/usr/bin/env bash
# Calibrates the critical stretch s_c of one material (paper §3, §4.2): finds s_c such that the
# simulated UCS of a cylinder of that material alone (D 50 × H 100 mm by default, lattice
# points, rigid platens) is the measured UCS within ±TOL:
#   MATERIAL=cement  paper Table 2 properties, UCS 85 MPa (paper §3, §4.2);
#   MATERIAL=rock    the paper's granite (Table 1: E 55 GPa, ν 0.2), UCS 150 MPa (paper §3).
# The UCS of a brittle PD solid grows monotonically with s_c (close to linearly), so the root
# is bracketed in [LO, HI] (the bracket is widened, ×2 per try, when it does not hold the
# target) and found by regula falsi with the Illinois modification: bisection's guarantee in far
# fewer runs. START (e.g. the s_c of a neighbouring resolution) replaces the bracket's first pair
# by START and START × target / UCS(START): two runs when UCS ∝ s_c holds to within TOL.
#
# A calibration belongs to its resolution and model: the lattice spacing, the horizon, the
# strain rate, the cylinder's size and point method, and the surface correction. They are written into the result, with KEY (the
# pipelines name the file after them and refuse one whose KEY is not theirs).
#
# usage: calibrate.sh OUTFILE.mk   (variables from the environment, defaults below)
# writes OUTFILE.mk ("<PREFIX>_SC := value" and the resolution it belongs to) and
#        OUTFILE.csv (s_c, UCS, E of every run); runs in OUTFILE.runs/
set -euo pipefail
outfile="${1:?usage: calibrate.sh OUTFILE.mk}"
bin="${BIN:?BIN must point at the built tools}"
material="${MATERIAL:-cement}"
case "$material" in
  cement) prefix=CEMENT; target="${TARGET_UCS:-85e6}"; lo="${LO:-8e-4}"; hi="${HI:-1.6e-3}" ;;
  rock)   prefix=ROCK;   target="${TARGET_UCS:-150e6}"; lo="${LO:-5e-4}"; hi="${HI:-1.2e-3}" ;;
  *) echo "calibrate: MATERIAL '$material': use cement or rock" >&2; exit 2 ;;
esac
tol="${TOL:-1e6}"                # [Pa]
rate="${STRAIN_RATE:-1}"         # [1/s] must match the sweeps (see docs/pipelines.md)
spacing="${CYL_SPACING:-0.0033}" # [m]   must match the sweeps' spacing
horizon="${HORIZON:-0.01}"       # [m]   must match the sweeps' horizon
size="${CYL_SIZE:-0.05:0.1}"
method="${CYL_METHOD:-lattice}"
correction="${SURFACE_CORRECTION:-affine}"  # pdsolve --surface-correction: the PD model
key="${KEY:-}"
threads="${THREADS:-0}"
max_iter="${MAX_ITER:-12}"

runs="${outfile%.mk}.runs"
csv="${outfile%.mk}.csv"
mkdir -p "$runs"
[ -f "$runs/cylinder.stl" ] || "$bin/rockgen" --cylinder "$size" -o "$runs/cylinder.stl" -q
echo "s_c,ucs_pa,youngs_modulus_pa" > "$csv.tmp"

# ucs S → prints the UCS [Pa] of the cylinder with critical stretch S (and logs the run).
ucs() {
  local s="$1" d="$runs/sc-$1"
  mkdir -p "$d"
  if [ ! -f "$d/report/summary.csv" ]; then
    local t0=$SECONDS
    "$bin/mesh2points" "$runs/cylinder.stl" --method "$method" --spacing "$spacing" --horizon "$horizon" \
      --material "$material" --critical-stretch "$s" -o "$d/cylinder.h5" -q --threads "$threads"
    "$bin/cement" "$d/cylinder.h5" --scheme none --platens rigid -o "$d/sample.h5" -q
    "$bin/pdsolve" "$d/sample.h5" -o "$d/result.h5" --strain-rate "$rate" --max-strain 0.02 \
      --surface-correction "$correction" -q --threads "$threads"
    "$bin/postproc" "$d/result.h5" -o "$d/report" --no-plots -q
    echo "calibrate: $material run s_c = $s took $((SECONDS - t0)) s" >&2
  fi
  local row u e
  row="$(sed -n 2p "$d/report/summary.csv")"
  u="$(echo "$row" | cut -d, -f4)"
  e="$(echo "$row" | cut -d, -f5)"
  echo "$s,$u,$e" >> "$csv.tmp"
  echo "calibrate: $material s_c = $s -> UCS = $(awk -v u="$u" 'BEGIN{printf "%.3f", u/1e6}') MPa" >&2
  echo "$u"
}

f() { awk -v u="$1" -v t="$target" 'BEGIN{printf "%.17g", u - t}'; }
within() { awk -v r="$1" -v t="$tol" 'BEGIN{exit !(r < t && r > -t)}'; }
if [ -n "${START:-}" ]; then
  # A guess (e.g. this material's s_c at a neighbouring resolution): UCS ∝ s_c is nearly exact,
  # so START and START × target / UCS(START) make the first pair, often already within TOL.
  u0="$(ucs "$START")"
  s1="$(awk -v s="$START" -v u="$u0" -v t="$target" 'BEGIN{printf "%.6g", s * t / u}')"
  # START within TOL: the pair is START twice (one run, one row of the .csv).
  if within "$(f "$u0")"; then s1="$START"; u1="$u0"; else u1="$(ucs "$s1")"; fi
  if awk -v a="$START" -v b="$s1" 'BEGIN{exit !(a < b)}'; then
    lo="$START"; fl="$(f "$u0")"; hi="$s1"; fh="$(f "$u1")"
  else
    lo="$s1"; fl="$(f "$u1")"; hi="$START"; fh="$(f "$u0")"
  fi
else
  fl="$(f "$(ucs "$lo")")"
  fh="$(f "$(ucs "$hi")")"
fi
best=""
if within "$fh"; then best="$hi"; elif within "$fl"; then best="$lo"; fi
for ((w = 0; w < 4 && ${#best} == 0; ++w)); do
  awk -v a="$fl" -v b="$fh" 'BEGIN{exit !(a * b > 0)}' || break
  # Both ends on one side of the target: move the bracket towards it (UCS rises with s_c).
  if awk -v a="$fl" 'BEGIN{exit !(a > 0)}'; then
    hi="$lo"; fh="$fl"; lo="$(awk -v x="$lo" 'BEGIN{printf "%.6g", x / 2}')"; fl="$(f "$(ucs "$lo")")"
  else
    lo="$hi"; fl="$fh"; hi="$(awk -v x="$hi" 'BEGIN{printf "%.6g", x * 2}')"; fh="$(f "$(ucs "$hi")")"
  fi
done
if [ -z "$best" ] && awk -v a="$fl" -v b="$fh" 'BEGIN{exit !(a * b > 0)}'; then
  echo "calibrate: UCS(LO=$lo) and UCS(HI=$hi) lie on the same side of $target Pa: set LO/HI" >&2
  exit 1
fi
side=0
for ((k = 0; k < max_iter && ${#best} == 0; ++k)); do
  # Regula falsi point; Illinois: halve the stale end's residual when one end repeats.
  s="$(awk -v a="$lo" -v b="$hi" -v fa="$fl" -v fb="$fh" 'BEGIN{printf "%.6g", b - fb * (b - a) / (fb - fa)}')"
  fs="$(f "$(ucs "$s")")"
  if within "$fs"; then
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
mv "$csv.tmp" "$csv"
if [ -z "$best" ]; then
  echo "calibrate: no s_c within ±$tol Pa of $target Pa after $max_iter runs (see $csv)" >&2
  exit 1
fi
e_best="$(awk -F, -v s="$best" '$1 == s {print $3}' "$csv" | tail -1)"
u_best="$(awk -F, -v s="$best" '$1 == s {print $2}' "$csv" | tail -1)"
{
  echo "# $material critical stretch calibrated by pipelines/calibrate.sh on $(date -u +%F):"
  echo "# $material cylinder $size m, $method spacing $spacing m, horizon $horizon m, strain rate $rate 1/s,"
  echo "# surface correction $correction,"
  echo "# target UCS $target Pa ± $tol Pa; reached UCS $u_best Pa, E $e_best Pa (runs: $(basename "$csv"))."
  echo "${prefix}_SC := $best"
  echo "${prefix}_SC_KEY := $key"
  echo "${prefix}_SC_UCS := $u_best"
  echo "${prefix}_SC_E := $e_best"
} > "$outfile.tmp"
mv "$outfile.tmp" "$outfile"
echo "calibrate: ${prefix}_SC = $best -> $outfile" >&2
