#!/usr/bin/env bash
# The PETSc variant of the solver: configure build-petsc/ with -DGRANFLOW_USE_PETSC=ON (the
# solver only: no DEM, calibration, PTV or migration), build granflow and solver_test, and run
# the tests of label petsc: the solver unit tests and the PETSc-vs-Trilinos comparison
# (tests/backend) against the granflow of the Trilinos build REFERENCE_BUILD (default build/,
# made by run_tests.sh).
#   scripts/run_petsc_tests.sh [REFERENCE_BUILD] [-- CTEST ARGS...]
# Environment: GRANFLOW_PETSC_BUILD_DIR (default build-petsc), GRANFLOW_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
reference=build
if [ $# -gt 0 ] && [ "$1" != -- ]; then
  reference=$1
  shift
fi
[ "${1:-}" = -- ] && shift
reference=$(cd "$reference" 2> /dev/null && pwd) || {
  echo "run_petsc_tests: reference build folder not found (build it: bash scripts/build.sh)" >&2
  exit 1
}
if [ ! -x "$reference/granflow" ]; then
  echo "run_petsc_tests: $reference/granflow missing (build it: bash scripts/build.sh)" >&2
  exit 1
fi
build_dir=${GRANFLOW_PETSC_BUILD_DIR:-build-petsc}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_USE_PETSC=ON \
  -DGRANFLOW_WITH_DEM=OFF -DGRANFLOW_WITH_CALIBRATION=OFF -DGRANFLOW_WITH_PTV=OFF \
  -DGRANFLOW_WITH_MIGRATION=OFF \
  -DGRANFLOW_BACKEND_REFERENCE="$reference/granflow"
cmake --build "$build_dir" -j"${GRANFLOW_JOBS:-2}" --target granflow solver_test
# mpirun refuses root unless told; CI runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$build_dir"
ctest --output-on-failure -j2 -L petsc "$@"
