#!/usr/bin/env bash
# Solver benchmark: the dry default case (parameter_files/split_bottom_dry.prm) in swirl and full
# mode, optionally on several MPI ranks, and the cost growth over refinement levels (swirl).
# Reports wall time, DoFs, Newton and linear iterations and peak memory (GNU time).
#
#   benchmarks/solver/run_benchmark.sh [BUILD_DIR] [RANKS]
#
# Targets (2-core machine): swirl <= 10 s, full <= 60 s with >= 50,000 DoFs.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
ranks=${2:-1}
granflow=$build/granflow
out=${BENCHMARK_OUTPUT:-$build/benchmark_solver}
mkdir -p "$out"
run() {
  if [ "$ranks" -gt 1 ]; then
    mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$@"
  else
    "$@"
  fi
}
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d[sys.argv[2]])" "$1" "$2"; }

printf "%-6s %-5s %9s %9s %7s %9s %12s %10s\n" mode ranks n_dofs wall_s newton linear lin/step peak_MB
for mode in swirl full; do
  dir=$out/$mode
  /usr/bin/time -f "%M" -o "$out/$mode.mem" \
    bash -c "$(declare -f run); ranks=$ranks; run \"$granflow\" solve \"$root/parameter_files/split_bottom_dry.prm\" --set Mode=$mode --set \"Output/Directory=$dir\" --set Output/Quiet=true"
  s=$dir/summary.json
  printf "%-6s %-5s %9s %9.2f %7s %9s %12.1f %10.1f\n" "$mode" "$ranks" "$(field "$s" n_dofs)" \
    "$(field "$s" wall_time_s)" "$(field "$s" newton_iterations)" \
    "$(field "$s" linear_iterations_total)" "$(field "$s" linear_iterations_per_newton_step)" \
    "$(echo "$(cat "$out/$mode.mem") / 1024" | bc -l)"
done

echo
echo "cost growth (swirl, refinement_study.prm, 4 levels): time per DoF"
run "$granflow" refine "$root/parameter_files/refinement_study.prm" --levels 4 \
  --set "Output/Directory=$out/refine" --set Output/Quiet=true > /dev/null
python3 - "$out/refine/refinement.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(line for line in open(sys.argv[1]) if not line.startswith("#")))
print("%5s %9s %9s %12s %14s %9s" % ("level", "n_dofs", "wall_s", "us_per_dof", "us/(dof lnN)", "lin/step"))
for r in rows:
    n, t = int(r["n_dofs"]), float(r["wall_time_s"])
    print("%5s %9d %9.2f %12.2f %14.3f %9.1f" % (r["level"], n, t, 1e6 * t / n,
          1e6 * t / (n * math.log(n)), float(r["linear_iterations_per_step"])))
PY
