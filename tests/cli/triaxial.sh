#!/usr/bin/env bash
# Triaxial compression from the command line (issue #23 item 2, docs/pdsolve.md "Triaxial"):
# a bad confining pressure → exit status 1 naming --confining-pressure, no output left; the
# cement cylinder of tests/cli/pdsolve.sh at p = 2 MPa: σ₁ servo-held at p at the end of the
# isotropic stage, the /history columns of a triaxial run (none in a uniaxial one), the same
# result on 1 and 2 threads and after a restart from a checkpoint inside the isotropic stage;
# postproc's Mohr–Coulomb envelope through the peaks of a uniaxial and a triaxial run.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/pdsolve"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >>log.txt 2>&1 || fail "$* exited $? ($(tail -3 log.txt))"; }
if ! command -v h5diff >/dev/null; then
  echo "SKIP: h5diff (hdf5-tools) not installed"
  exit 0
fi
col() { h5dump -d "/history/$2" -y -w 0 "$1" | sed -n '/DATA {/,/}/p' | tr -s ', ' '\n' | grep -E '^[-+]?[0-9]'; }

cylinder_sample
# Bad pressures: negative, NaN, infinite; the message names the option and what to give.
for p in -1 nan inf; do
  expect 1 "--confining-pressure = $p must be ≥ 0 (0 = uniaxial, e.g. 2e6" -- sample.h5 --confining-pressure "$p" -q
done
expect 1 "--confining-pressure 2000000 needs --integrator verlet" -- sample.h5 --confining-pressure 2e6 \
  --integrator adr -q
# A Brazilian disc is no cylinder about its loading axis.
run "$bindir/rockgen" --disc 0.01:0.005 -o disc.stl
run "$bindir/mesh2points" disc.stl --method lattice --spacing 0.00125 --material cement --horizon 0.00375 -o disc.h5 -q
run "$bindir/cement" disc.h5 --scheme none --test brazilian --platens rigid -o disc-sample.h5 -q
expect 1 "this sample is a Brazilian disc" -- disc-sample.h5 --confining-pressure 2e6 -q

# p = 2 MPa; the isotropic stage (20 + 20 transit times) ends near step 1550, the run stops
# after its peak (ε_a 0.8 %) near step 4000 (about 5 s).
solve=("$bin" sample.h5 --confining-pressure 2e6 --strain-rate 20 --max-strain 0.02 --history-every 20
       --output-every 300 -q)
run "${solve[@]}" -o t1.h5 --threads 1
for c in confining_pressure deviatoric_stress strain_lateral strain_volumetric; do
  h5ls t1.h5/history | grep -q "^$c " || fail "/history has no $c"
done
# The row at step 1500, in the hold: σ₃ = p, σ₁ = p and q = σ₁ − σ₃ = 0 within 0.1 % of p, ε_v > 0.
row="$(paste <(col t1.h5 step) <(col t1.h5 stress) <(col t1.h5 confining_pressure) <(col t1.h5 deviatoric_stress) \
  <(col t1.h5 strain_volumetric) | awk '$1 == 1500')"
echo "$row" | awk '{ exit !($3 == 2e6 && ($2 - 2e6)^2 < (2e3)^2 && $4^2 < (2e3)^2 && $5 > 0) }' ||
  fail "the hold's row (step, σ₁, σ₃, q, ε_v) is '$row', not σ₁ = σ₃ = 2e6 within 0.1 %"
# The axial loading raises q far above p.
peak_q="$(col t1.h5 deviatoric_stress | sort -g | tail -1)"
awk -v q="$peak_q" 'BEGIN { exit !(q > 2e7) }' || fail "peak q $peak_q Pa: the axial loading did not load the sample"

# Threads and a restart from a checkpoint inside the isotropic stage (step 700): bit for bit.
run "${solve[@]}" -o t2.h5 --threads 2
same t1.h5 t2.h5 "1 and 2 threads"
run "${solve[@]}" -o part.h5 --threads 2 --steps 1000 --checkpoint-every 700 --keep-checkpoint --checkpoint ck.h5
[ "$(h5dump -d /state/u8/step ck.h5 | awk '/\(0\)/{print $2}')" = 700 ] || fail "no checkpoint at step 700"
run "$bin" --restart ck.h5 -o cont.h5 --steps 0 --threads 1 -q
same t1.h5 cont.h5 "restarted from the isotropic stage's checkpoint at step 700"

# A uniaxial run has none of the triaxial columns.
run "$bin" sample.h5 --strain-rate 20 --max-strain 0.02 --history-every 20 -o u.h5 -q
h5ls u.h5/history | grep -q confining_pressure && fail "a uniaxial run has /history/confining_pressure"

# postproc: the uniaxial run as σ₃ = 0 beside the triaxial one; the envelope through the two
# peaks, so σ_c' is the uniaxial peak and k = (σ₁(p) − σ_c')/p exactly.
run "$bindir/postproc" u.h5 t1.h5 -o report -q
[ "$(wc -l < report/triaxial.csv)" -eq 3 ] || fail "triaxial.csv: $(cat report/triaxial.csv)"
# (The group, "none, 1", holds a comma: the numbers are counted from the end of the line.)
read -r s0 s2 < <(awk -F, 'NR > 1 { s[$(NF - 3) + 0] = $(NF - 2) } END { print s[0], s[2000000] }' report/triaxial.csv)
fit="$(tail -1 report/mohr_coulomb.csv)"
echo "$fit" | awk -F, -v s0="$s0" -v s2="$s2" '{ k = (s2 - s0) / 2e6; sin_phi = (k - 1) / (k + 1)
  sc = $(NF - 4); kk = $(NF - 3); phi = $(NF - 2)
  exit !(s0 > 0 && (sc - s0)^2 < (1e-6 * s0)^2 && (kk - k)^2 < (1e-6 * k)^2 &&
         (phi - atan2(sin_phi, sqrt(1 - sin_phi^2)) * 45 / atan2(1, 1))^2 < 1e-8) }' ||
  fail "mohr_coulomb.csv '$fit' is not the line through the peaks '$s0', '$s2'"
for f in q_strain.png mohr_coulomb.png; do
  [ -s "report/$f" ] || fail "postproc wrote no $f"
done

[ "$failures" -eq 0 ] && echo "cli.triaxial: all checks passed"
exit $((failures > 0))
