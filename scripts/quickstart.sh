#!/usr/bin/env bash
# The README's main job: installs the dependencies, builds, and runs the default pipeline on
# particles pdcgm generates itself (no external data) → out/quickstart/report/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
# Samples side by side, one OpenMP thread each (the steps scale better across samples).
make -C "$root/pipelines" quickstart -j "$(nproc)" THREADS=1 "$@"
