#!/usr/bin/env bash
# Install everything granflow needs on a fresh Debian 12 machine (run as root).
# Idempotent: when every package is present it only checks and says so.
#   scripts/install_dependencies.sh [--benchmarks]
# LAMMPS (Debian package lammps) is installed always: tests run it to check the DEM export and
# the importer on dumps it writes. --benchmarks is accepted for older instructions (it adds
# nothing now).
set -euo pipefail

packages=(
  # build
  cmake g++ make
  # deal.II 9.4 with PETSc, Trilinos, METIS, Open MPI, HDF5, p4est, GSL
  libdeal.ii-dev openmpi-bin libhdf5-openmpi-dev
  # the PETSc build of the solver (scripts/run_petsc_tests.sh): PETSc 3.18 with hypre and MUMPS
  # (libdeal.ii-dev pulls it in through petsc-dev; named so that the PETSc build's needs are seen)
  libpetsc-real-dev
  # libraries used directly
  libcli11-dev nlohmann-json3-dev libgsl-dev
  # tests: LAMMPS runs the exported DEM decks and writes dumps for the importer tests
  libgtest-dev libgmock-dev numdiff lammps
  # plots, DEM comparisons (snapshots are HDF5)
  python3 python3-matplotlib python3-numpy python3-scipy python3-h5py
)
if [ "${1:-}" = --benchmarks ]; then
  :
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
