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
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"
