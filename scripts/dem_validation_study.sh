#!/usr/bin/env bash
# Cross-code validation of the DEM in shear (docs/dem.md, "Validation in shear"): one prepared
# 60 deg wedge of the half-scale split-bottom cell (parameter_files/dem_validation_wedge60.prm),
# sheared as
#   ring360   granflow, the prepared wedge replicated into the full ring (--start-from)
#   lammps    LAMMPS, the same full ring exported with --export-lammps
#   wedge60   granflow, the wedge itself (--restart)
#   wedge120  granflow, the wedge replicated twice
#   wedge30, wedge15   granflow wedges prepared on their own (their own walls and grains)
# then coarse-grained with the same settings and compared (scripts/compare_dem_runs.py).
# Finished runs (summary.json present, or LAMMPS' log with "Total wall time") are not rerun.
#   scripts/dem_validation_study.sh [BUILD_DIR] [WORK_DIR]
# Cost on a 2-core machine: ~45 s preparation, then ~40 min for each of the two full rings
# (run side by side, one core each), ~25 min for the wedges. Needs the Debian package lammps.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
work=${2:-$root/output/dem_validation}
prm=$root/parameter_files/dem_validation_wedge60.prm
end_time=${GRANFLOW_VALIDATION_END_TIME:-2.5}
granflow=$build/granflow
mkdir -p "$work"
work=$(cd "$work" && pwd)
log() { echo "[$(date +%H:%M:%S)] $*"; }

dem() { # name, extra arguments...
  local name=$1
  shift
  if [ -f "$work/$name/summary.json" ]; then
    log "$name: done before"
    return
  fi
  log "$name: running"
  "$granflow" dem "$prm" --set "DEM/Output directory=$work/$name" \
    --set "DEM/End time=$end_time" "$@" > "$work/$name.log" 2>&1
  log "$name: finished"
}

# 1. Prepare the 60 deg wedge and export the full ring for LAMMPS.
if [ ! -f "$work/lammps/in.granflow" ]; then
  log "wedge60: preparing, exporting the ring for LAMMPS"
  "$granflow" dem "$prm" --set "DEM/Output directory=$work/wedge60" \
    --set "DEM/End time=$end_time" --export-lammps "$work/lammps" > "$work/prepare.log" 2>&1
fi

# 2. The two full rings side by side, one core each.
lammps_run() {
  if grep -q "Total wall time" "$work/lammps/log.lammps" 2> /dev/null; then
    log "lammps: done before"
    return
  fi
  log "lammps: running"
  (cd "$work/lammps" && lmp -in in.granflow -log log.lammps -screen none)
  log "lammps: finished"
}
lammps_run &
dem ring360 --start-from "$work/wedge60" --set "DEM/Geometry/Wedge angle=360" --set "DEM/Threads=1" &
wait

# 3. The wedges, two at a time.
dem wedge60 --restart "$work/wedge60" --set "DEM/Threads=1" &
dem wedge120 --start-from "$work/wedge60" --set "DEM/Geometry/Wedge angle=120" --set "DEM/Threads=1" &
wait
dem wedge30 --set "DEM/Geometry/Wedge angle=30" --set "DEM/Threads=1" &
dem wedge15 --set "DEM/Geometry/Wedge angle=15" --set "DEM/Threads=1" &
wait

# 4. Coarse-grain every run the same way and compare.
python3 "$root/scripts/compare_dem_runs.py" --granflow "$granflow" --work "$work" \
  --runs lammps ring360 wedge120 wedge60 wedge30 wedge15
