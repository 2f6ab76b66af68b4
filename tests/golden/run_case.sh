#!/usr/bin/env bash
# Golden-file regression test of one case (ASPECT style): solve tests/golden/<case>.prm and
# compare summary.json (deterministic entries, see golden_filter.py) and shear_band.csv with the
# stored references in tests/golden/<case>/ using numdiff.
#   run_case.sh GRANFLOW PYTHON CASE OUTPUT_DIR [solve|refine [GRANFLOW OPTIONS...]]
# (refine: two levels, level_1 compared).
# Tolerances: relative 1e-8 or absolute 1e-11 per number (numdiff accepts a number within
# either). The runs are deterministic and converge to residual ratios of 1e-11, so this only
# allows for round-off (another compiler, MPI reduction order); a changed discretization, rheology
# or band fit moves torques and band centres by far more (one mesh level: 3.5e-4 relative).
set -euo pipefail
granflow=$1
python=$2
case=$3
out=$4
command=${5:-solve}
shift $(($# < 5 ? $# : 5))
here=$(cd "$(dirname "$0")" && pwd)
ref=$here/$case
rm -rf "$out"
mkdir -p "$out"
if [ "$command" = refine ]; then
  "$granflow" refine "$here/$case.prm" --levels 2 --set "Output/Directory=$out" "$@"
  run=$out/level_1
else
  "$granflow" solve "$here/$case.prm" --set "Output/Directory=$out" "$@"
  run=$out
fi
"$python" "$here/golden_filter.py" "$run/summary.json" --like "$ref/summary.json" \
  --out "$out/summary.golden.json"
status=0
numdiff -q -r 1e-8 -a 1e-11 -s ' \t\n,:' "$ref/summary.json" "$out/summary.golden.json" ||
  { echo "golden $case: summary.json differs from $ref/summary.json:"; \
    numdiff -r 1e-8 -a 1e-11 -s ' \t\n,:' "$ref/summary.json" "$out/summary.golden.json" || true; \
    status=1; }
numdiff -q -r 1e-8 -a 1e-11 -s ' \t\n,' "$ref/shear_band.csv" "$run/shear_band.csv" ||
  { echo "golden $case: shear_band.csv differs from $ref/shear_band.csv:"; \
    numdiff -r 1e-8 -a 1e-11 -s ' \t\n,' "$ref/shear_band.csv" "$run/shear_band.csv" || true; \
    status=1; }
[ $status = 0 ] && echo "golden $case: summary.json and shear_band.csv match the references"
exit $status
