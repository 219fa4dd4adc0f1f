#!/usr/bin/env bash
# The Brazilian disc (issue #23 item 1) from the command line: bad disc options → exit status 1
# with a message naming --thickness (or the idle option), no output left behind; a pure-cement
# disc (rockgen --disc → mesh2points → cement --scheme none --test brazilian) loaded to failure
# by pdsolve and reported by postproc (σ_t = 2P/(π D t) in summary.csv, the load–displacement
# plot and the damage sheet); a bonds disc cut from the test packing lies on its edge, D × t.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/cement"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
packing="$(test_packing)" || exit 1
run() { "$@" 2>>log.txt || fail "$* exited $? ($(tail -3 log.txt))"; }
attr() { h5dump -a "/sample/$2" "$1" | sed -n 's/^ *(0): *//p' | tr -d '"'; }

# Bad discs: thicker than wide, NaN, negative, zero; the options of the other test.
expect 1 "--thickness 0.06 m exceeds --diameter 0.05 m" -- "$packing" --scheme bonds --test brazilian --thickness 0.06
expect 1 "--thickness" -- "$packing" --scheme bonds --test brazilian --thickness nan
expect 1 "--thickness" -- "$packing" --scheme bonds --test brazilian --thickness -0.01
expect 1 "--thickness" -- "$packing" --scheme bonds --test brazilian --thickness 0
expect 1 "--thickness has no effect with --test uniaxial" -- "$packing" --scheme bonds --thickness 0.02
expect 1 "--height has no effect with --test brazilian" -- "$packing" --scheme bonds --test brazilian --height 0.05
expect 2 "" -- "$packing" --scheme bonds --test shear

# The pure-cement disc D 20 × t 10 mm, lattice 1.25 mm, δ 3.75 mm, rigid platens.
run "$bindir/rockgen" --disc 0.02:0.01 -o disc.stl
run "$bindir/mesh2points" disc.stl --method lattice --spacing 0.00125 --material cement --horizon 0.00375 \
  --critical-stretch 0.0012 -o disc.h5 -q
# --scheme none measures the disc it is given: D and t are the input's.
expect 1 "--thickness has no effect with --scheme none" -- disc.h5 --scheme none --test brazilian --thickness 0.01
run "$bin" disc.h5 --scheme none --test brazilian --platens rigid -o sample.h5 -q
[ "$(attr sample.h5 test)" = brazilian ] || fail "/sample@test is '$(attr sample.h5 test)', not brazilian"
awk -v t="$(attr sample.h5 thickness)" -v d="$(attr sample.h5 diameter)" \
  'BEGIN { exit !(t > 0.0099 && t < 0.0101 && d > 0.0199 && d < 0.0201) }' ||
  fail "/sample@thickness, diameter: $(attr sample.h5 thickness), $(attr sample.h5 diameter), not 0.01, 0.02"
# A uniaxial sample says nothing of a test (its file is as before the option).
run "$bin" disc.h5 --scheme none --platens rigid -o uniaxial.h5 -q
h5dump -a /sample/test uniaxial.h5 >/dev/null 2>&1 && fail "a uniaxial sample has /sample@test"

run "$bindir/pdsolve" sample.h5 -o result.h5 --strain-rate 2 --max-strain 0.02 --threads 2 -q
h5ls result.h5/history | grep -q force_top || fail "/history has no force_top"
run "$bindir/postproc" result.h5 -o report -q
header="$(head -1 report/summary.csv)"
for col in tensile_strength_pa peak_load_n disc_thickness_m test; do
  echo "$header" | tr ',' '\n' | grep -qx "$col" || fail "summary.csv lacks $col: $header"
done
# σ_t = 2P/(π D t) from the row's own P, D and t; the test type brazilian.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { st = $c["tensile_strength_pa"]; p = $c["peak_load_n"]; d = $c["disc_diameter_m"]; t = $c["disc_thickness_m"];
    ok = st > 0 && (st - 2 * p / (3.14159265358979 * d * t))^2 < (1e-9 * st)^2 && $c["test"] == "brazilian" }
  END { exit !ok }' report/summary.csv || fail "summary.csv's σ_t is not 2P/(π D t): $(cat report/summary.csv)"
for f in load_displacement.png damage_brazilian.png; do
  [ -s "report/$f" ] || fail "postproc wrote no $f"
done

# A bonds disc of the test packing: on its edge, x extent within t, /sample says D, t.
run "$bin" "$packing" --scheme bonds --test brazilian --diameter 0.04 --thickness 0.02 --cement-fraction 0.05 \
  --spacing 0.005 --platens rigid -o cgm.h5 --threads 2 -q
[ "$(attr cgm.h5 test)" = brazilian ] || fail "the bonds disc's /sample@test is '$(attr cgm.h5 test)'"
h5dump -d /points/x cgm.h5 | sed -n 's/^ *([0-9]*,[0-9]*): *//p' | tr ',' '\n' | awk 'NF' |
  awk -v c="$(attr cgm.h5 center | cut -d, -f1)" 'NR % 3 == 1 { x = $1 - c; if (x > m) m = x; if (-x > m) m = -x }
    END { exit !(m > 0 && m < 0.0101) }' || fail "the bonds disc's points reach beyond t/2 from its centre in x"

[ "$failures" -eq 0 ] && echo "cli.brazilian: all checks passed"
exit $((failures > 0))
