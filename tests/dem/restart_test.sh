#!/bin/bash
# A run killed with SIGKILL between checkpoints and continued with --restart gives the same
# energy.csv, torque.csv and snapshots, byte for byte, as the uninterrupted run; so does a
# finished run extended by a restart with a later End time.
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

# A finished run is extended by a restart with a later End time (as LAMMPS' read_restart + run),
# bit for bit as if it had run on; a restart with nothing left to do says so and keeps the
# summary of the run that got there.
short=("${common[@]}" --set "DEM/End time=0.06" --set "DEM/Output directory=short")
"$bin" dem "$prm" "${short[@]}" > short.log 2>&1 || { echo "short run failed"; cat short.log; exit 1; }
cp short/summary.json short_summary.json
"$bin" dem "$prm" "${short[@]}" --restart short > again.log 2>&1 \
  || { echo "restart of a finished run failed"; cat again.log; exit 1; }
if ! grep -q "nothing to do" again.log; then
  echo "a restart with nothing to do did not say so:"
  cat again.log
  status=1
fi
cmp -s short/summary.json short_summary.json || { echo "the summary of the finished run was replaced"; status=1; }
"$bin" dem "$prm" "${common[@]}" --set "DEM/Output directory=short" --restart short \
  > extend.log 2>&1 || { echo "extension failed"; cat extend.log; exit 1; }
grep -q "extending the run from 0.0[0-9]* s to 0.12 s of shear" extend.log || { echo "no extension message"; cat extend.log; status=1; }
for f in energy.csv torque.csv $(cd full && ls snapshots/*.h5); do
  if ! cmp -s "full/$f" "short/$f"; then
    echo "DIFFERENT after extension: $f"
    status=1
  fi
done
[ "$(ls short/snapshots | wc -l)" -eq "$(ls full/snapshots | wc -l)" ] \
  || { echo "the extended run has other snapshots than the uninterrupted one"; status=1; }
[ $status -eq 0 ] && echo "an extended run continues the finished one bit for bit"
exit $status
