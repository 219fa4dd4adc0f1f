#!/usr/bin/env bash
# The whole pdsolve step of issue #22 (docs/profile.md, "The step's own cost"): the 20,304-point
# lattice cylinder (D 50 × H 100 mm, h = H/47, δ = 3.015 h, cement, rigid platens, no damage),
# 1000 steps from rest on 1 thread, output (frames) included. Prints the loop's time per step
# and its phases from the result's /history@loop_time_* attributes.
#
# usage: bench/cylinder_step.sh [BIN [WORKDIR]]   (BIN: the built tools, default build/tools)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$(cd "${1:-$root/build/tools}" && pwd)"
work="${2:-$(mktemp -d)}"
mkdir -p "$work"
cd "$work"
if [ ! -f sample.h5 ]; then
  "$bin/rockgen" --cylinder 0.05:0.1 -o cyl.stl -q
  "$bin/mesh2points" cyl.stl --method lattice --spacing 0.0021277 --horizon 0.006415 --material cement \
    -o cyl.h5 -q
  "$bin/cement" cyl.h5 --scheme none --platens rigid -o sample.h5 -q
fi
"$bin/pdsolve" sample.h5 -o run.h5 --steps 1000 --no-damage --threads 1 -q
attr() { h5dump -a "/history/$1" run.h5 | sed -n 's/.*(0): *//p'; }
wall="$(attr loop_wall_time)"
awk -v w="$wall" 'BEGIN { printf "cylinder_step: %.2f ms per step (1000 steps, 1 thread)\n", w }'
for phase in bonds contact integration output other energy; do
  awk -v p="$phase" -v t="$(attr "loop_time_$phase")" -v w="$wall" \
    'BEGIN { printf "  %-12s %7.3f s  %5.1f %%\n", p, t, 100 * t / w }'
done
