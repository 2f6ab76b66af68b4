#!/bin/bash
# A solve that cannot converge stops with exit code 3 and a clear message, and leaves no
# summary.json claiming convergence, also in a directory that held a complete earlier run.
# usage: not_converged.sh GRANFLOW PRM WORK_DIR [--set ENTRY=VALUE ...]
set -u
. "$(dirname "$0")/script_arguments.sh"
out=$work/run
"$bin" solve "$prm" "$@" --set "Output/Directory=$out" > "$work/good.log" 2>&1 \
  || { echo "the converging solve failed"; cat "$work/good.log"; exit 1; }
grep -q '"converged": true' "$out/summary.json" || { echo "no converged summary"; exit 1; }

status=0
# one Newton step allowed; an absurd regularization (a strain-rate floor 1e-30 1/s, eta_max
# 1e30 Pa s) with few steps
cases=("Nonlinear solver/Maximum iterations=1"
       "Rheology/Regularization/Strain rate floor=1e-30;Rheology/Regularization/Maximum viscosity=1e30;Nonlinear solver/Maximum iterations=3")
for c in "${cases[@]}"; do
  sets=()
  IFS=';' read -ra entries <<< "$c"
  for e in "${entries[@]}"; do sets+=(--set "$e"); done
  start=$(date +%s.%N)
  "$bin" solve "$prm" "$@" "${sets[@]}" --set "Output/Directory=$out" > "$work/bad.log" 2>&1
  code=$?
  elapsed=$(echo "$(date +%s.%N) - $start" | bc)
  message=$(grep "failed:" "$work/bad.log" | head -1)
  if [ $code -ne 3 ]; then
    echo "FAIL [$c]: exit code $code, expected 3"; cat "$work/bad.log"; status=1
  elif ! grep -Eq "granflow solve: failed: .*(converge|Maximum iterations)" "$work/bad.log"; then
    echo "FAIL [$c]: no clear message"; cat "$work/bad.log"; status=1
  elif [ -e "$out/summary.json" ] || [ -e "$out/shear_band.csv" ]; then
    echo "FAIL [$c]: a result that looks complete is left: $(ls "$out")"; status=1
  elif [ ! -s "$out/failed_convergence.csv" ]; then
    echo "FAIL [$c]: no failed_convergence.csv"; status=1
  else
    echo "ok [$c]: exit 3 after ${elapsed} s: $message"
  fi
done
exit $status
