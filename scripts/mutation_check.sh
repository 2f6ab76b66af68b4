#!/usr/bin/env bash
# Mutation check of the test suite: apply one deliberate bug at a time to the source, rebuild
# (in build-mutation/, so build/ stays intact), run the tests that should notice, record which
# went red, and restore the source. Every mutation must turn at least one test red.
#
#   bash scripts/mutation_check.sh [--only REGEX] [--list]
#
# --only runs the mutations whose name matches REGEX (bash =~); GRANFLOW_MUTATION_TARGETS
# (default "granflow solver_test dem_test") are the executables rebuilt, GRANFLOW_JOBS the
# parallel build and test jobs (default 2).
#
# Writes build-mutation/mutation_table.md (the table of docs/testing.md) and exits 1 if a
# mutation survived (no test failed) or a baseline test fails without mutation. The mutated
# files must be unmodified in git before the start; they are restored with `git checkout --`
# after every mutation and on any exit (also Ctrl-C).
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${GRANFLOW_MUTATION_BUILD_DIR:-build-mutation}
jobs=${GRANFLOW_JOBS:-2}

# name | file | exact text | replacement | ctest regex of the tests that should notice
mutations=(
  "r-weighted term sign|solver/swirl_solver.cc|    g[0] -= u / x[0];|    g[0] += u / x[0];|^SwirlSolver\.|^SplitBottom\.CoarseRegression"
  "factor 2 in gdot|solver/swirl_solver.cc|        const double       gdot = 0.5 * g.norm();|        const double       gdot = g.norm();|^SplitBottom\.CoarseRegression|^solver_cli_solve_dry$|^Mpi\."
  "dropped tangential force|dem_calibration/dem/engine.cc|          fab += ft;|          // fab += ft;|^DemContact\.(Oblique|WallTorque)"
  "wedge image rotation|dem_calibration/dem/engine.cc|      t.s            = std::sin(a);|      t.s            = -std::sin(a);|^DemPeriodicWedge\.(Crossing|Rotating|ContactAcross)"
  "torque weight r_i -> 1 (continuum)|solver/swirl_solver.cc|    const double r = volume_weight(support.at(i));|    const double r = 1.0;|^SwirlSolver\.Couette|^solver_cli_solve_dry$|^Mpi\."
  "DEM wall torque without the spin term|dem_calibration/dem/engine.cc|      const double tz = position[i].x * force[i].y - position[i].y * force[i].x + torque[i].z;|      const double tz = position[i].x * force[i].y - position[i].y * force[i].x;|^DemContact\.WallTorque|^DemStaticBed\."
  "liquid split at rupture (all to one side)|dem_calibration/dem/engine.cc|      const double        half[2] = {0.5 * volume, volume - 0.5 * volume};|      const double        half[2] = {volume, 0.0};|^DemLiquidMigration\.(Rupture|TotalLiquid)"
)
# the executables those tests need
read -r -a targets <<<"${GRANFLOW_MUTATION_TARGETS:-granflow solver_test dem_test}"

only=""
if [ "${1:-}" = "--list" ]; then
  for m in "${mutations[@]}"; do echo "${m%%|*}"; done
  exit 0
fi
[ "${1:-}" = "--only" ] && only=${2:-}

files=$(for m in "${mutations[@]}"; do IFS='|' read -r _ f _ <<<"$m"; echo "$f"; done | sort -u)
for f in $files; do
  if ! git diff --quiet -- "$f" || ! git diff --cached --quiet -- "$f"; then
    echo "mutation_check: $f has uncommitted changes; commit or stash them first" >&2
    exit 2
  fi
done
restore() { for f in $files; do git checkout -- "$f"; done; }
trap restore EXIT
trap 'restore; exit 130' INT TERM

# apply FILE FROM TO: replace the one exact occurrence of FROM (fails if not exactly one)
apply() {
  python3 - "$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"mutation_check: '{old}' occurs {text.count(old)} times in {path}")
open(path, "w").write(text.replace(old, new))
EOF
}

build_targets() {
  nice -n 19 cmake --build "$build" -j"$jobs" --target "${targets[@]}" >"$build/build.log" 2>&1
}

# run_tests REGEX...: prints the names of the failed tests (one a line); "BUILD FAILED" if so
run_tests() {
  local regex
  regex=$(IFS='|'; echo "$*")
  (cd "$build" && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    nice -n 19 ctest -j"$jobs" -R "$regex" --timeout 300 >ctest.log 2>&1)
  if ! grep -q "tests passed" "$build/ctest.log"; then
    echo "NO TESTS RAN"
    return
  fi
  sed -n '/The following tests FAILED/,$p' "$build/ctest.log" | grep -E '^\s+[0-9]+ - ' |
    sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/'
}

mkdir -p "$build"
if [ ! -f "$build/CMakeCache.txt" ]; then
  nice -n 19 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build/configure.log" 2>&1 ||
    { echo "configure failed, see $build/configure.log"; exit 1; }
fi
table="$build/mutation_table.md"
echo "| mutation | file | tests run | tests that failed |" >"$table"
echo "| --- | --- | --- | --- |" >>"$table"
status=0

echo "mutation_check: baseline build and tests"
build_targets || { echo "baseline build failed, see $build/build.log"; exit 1; }
# the tests must be green without mutation, or a red one proves nothing
all_regexes=()
for m in "${mutations[@]}"; do
  IFS='|' read -r name _ _ _ regexes <<<"$m"
  [ -n "$only" ] && ! [[ "$name" =~ $only ]] && continue
  IFS='|' read -r -a regex <<<"$regexes"
  all_regexes+=("${regex[@]}")
done
baseline=$(run_tests "${all_regexes[@]}")
if [ -n "$baseline" ]; then
  echo "mutation_check: without any mutation these fail: $baseline" >&2
  exit 1
fi
for m in "${mutations[@]}"; do
  IFS='|' read -r name file from to regexes <<<"$m"
  [ -n "$only" ] && ! [[ "$name" =~ $only ]] && continue
  IFS='|' read -r -a regex <<<"$regexes"
  echo "mutation_check: $name ($file)"
  apply "$file" "$from" "$to" || { status=1; restore; continue; }
  if build_targets; then
    failed=$(run_tests "${regex[@]}")
  else
    failed="BUILD FAILED"
  fi
  restore
  n_run=$(grep -Eo '[0-9]+ tests? failed out of [0-9]+' "$build/ctest.log" | grep -Eo '[0-9]+$')
  list=$(echo "$failed" | sed '/^$/d' | paste -sd ' ' | sed 's/ /, /g')
  if [ -z "$list" ] || [ "$list" = "NO TESTS RAN" ] || [ "$list" = "BUILD FAILED" ]; then
    echo "  SURVIVED: ${list:-no test failed}"
    status=1
    list="**none (survived)** ${list}"
  else
    echo "  caught by: $list"
  fi
  echo "| $name | \`$file\` | \`$(echo "$regexes" | sed 's/|/\\|/g')\` (${n_run:-?} tests) | $list |" >>"$table"
done
build_targets >/dev/null 2>&1 || true # leave the build of the restored source
echo
cat "$table"
exit $status
