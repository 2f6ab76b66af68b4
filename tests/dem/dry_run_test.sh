#!/bin/bash
# parameter_files/dem_split_bottom_dry.prm (Table 2.1, 30 deg wedge, ~12,000 free particles)
# runs and writes every DEM output. The preparation is cut short (it takes ~0.65 s of simulated
# time, minutes on 2 cores): relaxation ratio 10, 0.01 s of pouring, then 0.005 s of shear.
# usage: dry_run_test.sh GRANFLOW PRM WORKDIR
set -u
bin=$1
prm=$2
work=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$bin" dem "$prm" --set "DEM/End time=0.005" \
  --set "DEM/Preparation/Relaxation energy ratio=10" \
  --set "DEM/Preparation/Minimum time=0.01" \
  --set "DEM/Output/Snapshot interval=0.005" \
  --set "DEM/Output/Text dump=true" \
  --set "DEM/Output/Progress interval=1000" \
  --set "DEM/Output directory=dry" > run.log 2>&1 || { echo "granflow dem failed"; cat run.log; exit 1; }
status=0
for f in summary.json energy.csv torque.csv original.prm parameters.prm checkpoint/checkpoint.bin \
  snapshots/snapshot_000000.h5 snapshots/snapshot_000001.h5; do
  [ -s "dry/$f" ] || { echo "missing or empty: $f"; status=1; }
done
# energy.csv: a header and at least one row per 0.01 s of the 0.015 s run
[ "$(wc -l < dry/energy.csv)" -ge 2 ] || { echo "energy.csv has no rows"; status=1; }
grep -q '"particles": 1[0-9][0-9][0-9][0-9],' dry/summary.json \
  || { echo "summary.json: unexpected particle count"; cat dry/summary.json; status=1; }
# the snapshots open in ParaView: their XDMF sidecars and time series match the HDF5 files
/usr/bin/python3 "$here/xdmf_check.py" dry/snapshots || status=1
# energy.csv and torque.csv say their units
for f in energy.csv torque.csv; do
  grep -q "^# units: t, shear_time \[s\]" "dry/$f" || { echo "$f has no units line"; status=1; }
done
# energy.png and torque.png (scripts/plot_dem.py; matplotlib is installed with the dependencies)
for f in energy.png torque.png; do
  [ "$(head -c 8 "dry/$f" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] \
    || { echo "granflow dem did not draw $f"; grep -i notice run.log; status=1; }
done
[ $status -eq 0 ] && echo "dem_split_bottom_dry.prm runs and writes all outputs"
exit $status
