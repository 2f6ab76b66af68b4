#!/usr/bin/env bash
# Build the fast unit tests with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ and run them. Not part of every test run (a separate build, ~3x slower tests).
#
# usage: scripts/run_sanitizers.sh [TARGETS...]
#   TARGETS  GoogleTest executables to build and run (default: core_test rheology_test dem_test,
#            the unit tests of labels core, rheology and dem); e.g. add solver_test. Every
#            GoogleTest case of the executables built in the build directory runs.
# environment: GRANFLOW_SANITIZERS (default "address;undefined"), JOBS (default 2),
#              BUILD_DIR (default build-sanitize).
#
# Any sanitizer report is fatal (-fno-sanitize-recover=all, halt_on_error): the test fails.
# Leak checking is off: Open MPI, PETSc and HDF5 keep allocations until exit that are not
# granflow's to free.
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$(pwd)
build_dir=${BUILD_DIR:-build-sanitize}
sanitizers=${GRANFLOW_SANITIZERS:-address;undefined}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(core_test rheology_test dem_test)

mkdir -p "$build_dir"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
  -DGRANFLOW_SANITIZERS="$sanitizers" "${launcher[@]}" > "$build_dir/configure.log" 2>&1 \
  || { cat "$build_dir/configure.log"; exit 1; }
nice -n 19 cmake --build "$build_dir" -j"${JOBS:-2}" --target "${targets[@]}"

export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# ctest -R '\.': the GoogleTest cases (named Suite.Case) of the executables built in this build
# directory, one process per case; command-line tests (no dot in their names, they need the
# granflow executable) and executables not built are left out.
cd "$build_dir"
nice -n 19 ctest --output-on-failure -j"${JOBS:-2}" -R '\.'
