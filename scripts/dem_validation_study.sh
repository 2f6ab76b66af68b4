#!/usr/bin/env bash
# Validation of the DEM in shear against LAMMPS, and the wedge-angle study (docs/dem.md,
# "Validation in shear"): the half-scale split-bottom cell of
# parameter_files/dem_validation_wedge60.prm (R_i 7.35, R_s 42.5, R_o 55, H 19.15 mm, thesis
# contact law, 0.2 rev/s, 2.5 s of shear).
#   prepared  a 60 deg wedge poured and relaxed with the former wall rule (Wall lattice = dense),
#             exported for LAMMPS as the full ring
#   lammps    LAMMPS: that ring (same grains, walls, law)
#   ring360   granflow: the same ring (--start-from, the wedge replicated x6)
#   wedge60   granflow: the prepared wedge itself; wedge120: replicated x2
#   ring_native, wedge60n, wedge30n, wedge15n
#             granflow: the full ring and wedges prepared on their own with the default wall
#             rule (Wall lattice = nearest)
# then every run is coarse-grained the same way and compared (scripts/compare_dem_runs.py):
#   codes.md    ring360 against lammps (same state)
#   periodic.md wedge60, wedge120 against ring360 (same walls)
#   angles.md   ring360 (former walls) and the wedges against ring_native
# Finished runs (summary.json, or LAMMPS' log with "Total wall time") are not rerun.
#   scripts/dem_validation_study.sh [BUILD_DIR] [WORK_DIR]
# Cost on 2 cores: ~1 min preparation; the three full rings ~25-40 min each on one core;
# the wedges 3-10 min each. Needs the Debian package lammps.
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
    --set "DEM/End time=$end_time" --set "DEM/Threads=1" "$@" > "$work/$name.log" 2>&1
  log "$name: finished"
}

lammps_run() {
  if grep -q "Total wall time" "$work/lammps/log.lammps" 2> /dev/null; then
    log "lammps: done before"
    return
  fi
  log "lammps: running"
  (cd "$work/lammps" && lmp -in in.granflow -log log.lammps -screen none)
  log "lammps: finished"
}

# 1. The prepared wedge (2 threads: bitwise the same state at every run of this script).
if [ ! -f "$work/lammps/in.granflow" ]; then
  log "prepared: pouring and relaxing the 60 deg wedge, exporting the ring for LAMMPS"
  "$granflow" dem "$prm" --set "DEM/Output directory=$work/prepared" \
    --set "DEM/Geometry/Wall lattice=dense" --set "DEM/End time=$end_time" \
    --export-lammps "$work/lammps" > "$work/prepared.log" 2>&1
fi

# 2. The same ring in both codes, side by side (one core each).
lammps_run &
dem ring360 --start-from "$work/prepared" --set "DEM/Geometry/Wedge angle=360"
wait

# 3. The same state in periodic wedges; the cell prepared on its own with the default walls.
dem wedge60 --start-from "$work/prepared" &
dem wedge120 --start-from "$work/prepared" --set "DEM/Geometry/Wedge angle=120"
wait
dem ring_native --set "DEM/Geometry/Wedge angle=360" &
dem wedge60n
dem wedge30n --set "DEM/Geometry/Wedge angle=30"
dem wedge15n --set "DEM/Geometry/Wedge angle=15"
wait

# 4. The same coarse-graining for every run, three comparisons.
compare() {
  local name=$1
  shift
  /usr/bin/python3 "$root/scripts/compare_dem_runs.py" --granflow "$granflow" --work "$work" \
    --name "$name" --runs "$@"
}
compare codes lammps ring360
compare periodic ring360 wedge60 wedge120
compare angles ring_native ring360 wedge60n wedge30n wedge15n
