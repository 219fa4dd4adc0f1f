#!/usr/bin/env bash
# Configures and builds pdcgm into build/ (Release). Used by test.sh, quickstart.sh and CI.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PDCGM_BUILD_DIR:-$root/build}"
# Ninja for a new build folder (it schedules the 220 compiles better than make's recursion);
# a folder configured before keeps its generator, which CMake cannot change in place.
generator=()
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release ${PDCGM_CMAKE_ARGS:-}
cmake --build "$build" -j "$(nproc)"
