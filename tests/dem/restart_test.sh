#!/bin/bash
# A run killed with SIGKILL between checkpoints and continued with --restart gives the same
# energy.csv, torque.csv and snapshots, byte for byte, as the uninterrupted run.
# usage: restart_test.sh GRANFLOW PRM WORKDIR
set -u
bin=$1
prm=$2
work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
common=(--set "DEM/End time=0.12"
        --set "DEM/Preparation/Relaxation energy ratio=10"
        --set "DEM/Preparation/Minimum time=0.04"
        --set "DEM/Output/Checkpoint interval=0.02"
        --set "DEM/Output/Snapshot interval=0.025"
        --set "DEM/Output/Progress interval=1000")
"$bin" dem "$prm" "${common[@]}" --set "DEM/Output directory=full" > full.log 2>&1 \
  || { echo "uninterrupted run failed"; cat full.log; exit 1; }

"$bin" dem "$prm" "${common[@]}" --set "DEM/Output directory=killed" > killed.log 2>&1 &
pid=$!
# wait for the third checkpoint (energy.csv is written with each one), then a little more
for _ in $(seq 1 600); do
  rows=$(cat killed/energy.csv 2> /dev/null | wc -l)
  [ "$rows" -ge 12 ] && break
  sleep 0.1
done
sleep 0.3
if [ -e killed/summary.json ] || ! kill -9 "$pid" 2> /dev/null; then
  echo "the run ended before it could be killed; the test is void"
  exit 1
fi
wait "$pid" 2> /dev/null
echo "killed after $(($(wc -l < killed/energy.csv) - 1)) energy rows"

"$bin" dem "$prm" "${common[@]}" --set "DEM/Output directory=killed" --restart killed \
  > restart.log 2>&1 || { echo "restart failed"; cat restart.log; exit 1; }

status=0
for f in energy.csv torque.csv $(cd full && ls snapshots/*.h5); do
  if ! cmp -s "full/$f" "killed/$f"; then
    echo "DIFFERENT: $f"
    status=1
  fi
done
[ "$(ls full/snapshots | wc -l)" -ge 4 ] || { echo "too few snapshots"; status=1; }
[ $status -eq 0 ] && echo "restart reproduces the uninterrupted run bit for bit"
exit $status
