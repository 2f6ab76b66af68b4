#!/usr/bin/env bash
# Install everything granflow needs on a fresh Debian 12 machine (run as root).
# Idempotent: when every package is present it only checks and says so.
#   scripts/install_dependencies.sh [--benchmarks]
# --benchmarks also installs LAMMPS (Debian package lammps) for benchmarks/dem/run_benchmark.sh;
# the build, the tests and CI do not need it.
set -euo pipefail

packages=(
  # build
  cmake g++ make
  # deal.II 9.4 with PETSc, Trilinos, METIS, Open MPI, HDF5, p4est, GSL
  libdeal.ii-dev openmpi-bin libhdf5-openmpi-dev
  # libraries used directly
  libcli11-dev nlohmann-json3-dev libgsl-dev
  # tests
  libgtest-dev libgmock-dev numdiff
  # plots
  python3 python3-matplotlib python3-numpy python3-h5py
)
if [ "${1:-}" = --benchmarks ]; then
  packages+=(lammps)
elif [ $# -gt 0 ]; then
  echo "install_dependencies: unknown option '$1' (allowed: --benchmarks)" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages present."
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install_dependencies: missing packages: ${missing[*]}" >&2
  echo "install_dependencies: run as root (or with sudo) to install them." >&2
  exit 1
fi

echo "install_dependencies: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y --no-install-recommends "${missing[@]}"
