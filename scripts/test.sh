#!/usr/bin/env bash
# The README's test command: installs the dependencies, builds, runs every ctest label
# (unit, physics validation, cli, pipeline smoke).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
build="${PDCGM_BUILD_DIR:-$root/build}"
# Tests run side by side: OpenMP threads must not spin-wait for descheduled partners.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
# A real single-node Slurm for the pipeline test's sbatch sweep (needs root: slurmd runs the
# jobs as their user). PDCGM_NO_SLURM=1 skips it; without it the test runs the local sweep only.
if [ "$(id -u)" -eq 0 ] && [ -z "${PDCGM_NO_SLURM:-}" ] && command -v slurmd > /dev/null; then
  slurm_dir="$build/slurm-local"
  trap '"$root/scripts/slurm-local.sh" stop "$slurm_dir" > /dev/null' EXIT
  if "$root/scripts/slurm-local.sh" start "$slurm_dir"; then
    export SLURM_CONF="$slurm_dir/slurm.conf"
  else
    echo "test: no local Slurm (see $slurm_dir/log); the pipeline test runs the local sweep only" >&2
  fi
fi
# The `reference` label redoes the slow committed references (data/reference/README.md, ≈ 25 min
# of CPU): on demand only, `scripts/test.sh -L reference`. Arguments replace the default filter.
[ "$#" -gt 0 ] || set -- -LE reference
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"
