#!/usr/bin/env bash
# Installs pdcgm's build and run dependencies from Debian 12 packages. Idempotent: packages
# already present are left alone. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # CGAL 5.5 (Mesh_3, PMP, Booleans)
  libassimp-dev                                     # surface readers (STL/OBJ/PLY/OFF)
  libeigen3-dev                                     # small dense linear algebra
  libembree-dev                                     # ray/point queries
  libhdf5-dev hdf5-tools                            # the data files, h5dump
  libcli11-dev                                      # command lines
  libomp-dev                                        # OpenMP runtime headers (GCC uses libgomp)
  libgtest-dev googletest libbenchmark-dev          # tests and benchmarks
  gnuplot-nox fonts-dejavu-core                     # PNG plots in postproc
  slurm-wlm munge                                   # SCHEDULER=slurm pipelines and their test
  libopenmpi-dev openmpi-bin                        # pdsolve under MPI (docs/mpi.md)
  python3-paraview                                  # ParaView's XDMF readers: tests/cli/xdmf_reader.sh
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
