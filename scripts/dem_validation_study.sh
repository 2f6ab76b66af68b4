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
#   lammps_np2, ring360_t2
#             second realizations of the two rings: LAMMPS on 2 ranks, granflow on 2 threads
#             (other round-off, so the chaotic trajectories part): how far two runs of the same
#             code from the same state differ is the yardstick for the code comparison
#   ring_native, wedge60n
#             granflow: the full ring and the 60 deg wedge prepared on their own with the
#             default wall rule (Wall lattice = nearest)
# (wedges below 48 deg do not fit this cell: the arc at R_i must hold two grains and the
# interaction gap). Every run is coarse-grained the same way and compared
# (scripts/compare_dem_runs.py):
#   codes.md    ring360, ring360_t2, lammps_np2 against lammps (same state)
#   periodic.md wedge60, wedge120 against ring360 (same walls)
#   walls.md    ring360 (former walls), wedge60n, lammps against ring_native
# Finished runs (summary.json, or LAMMPS' log with "Total wall time") are not rerun.
#   scripts/dem_validation_study.sh [BUILD_DIR] [WORK_DIR]
# Cost on 2 cores: ~1 min preparation; each full ring ~25-30 min of one core (LAMMPS: 29 min for
# 339,082 steps of 34,686 atoms); the wedges 5-15 min each. Needs the Debian package lammps.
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

lammps_run() { # directory, [MPI ranks]
  local name=$1 ranks=${2:-1}
  if grep -q "Total wall time" "$work/$name/log.lammps" 2> /dev/null; then
    log "$name: done before"
    return
  fi
  log "$name: running on $ranks rank(s)"
  (cd "$work/$name" && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun -np "$ranks" lmp -in in.granflow -log log.lammps -screen none)
  log "$name: finished"
}

# 1. The prepared wedge (2 threads: bitwise the same state at every run of this script).
if [ ! -f "$work/lammps/in.granflow" ]; then
  log "prepared: pouring and relaxing the 60 deg wedge, exporting the ring for LAMMPS"
  "$granflow" dem "$prm" --set "DEM/Output directory=$work/prepared" \
    --set "DEM/Geometry/Wall lattice=dense" --set "DEM/End time=$end_time" \
    --export-lammps "$work/lammps" > "$work/prepared.log" 2>&1
fi

# 2. The same ring in both codes, side by side (one core each), twice.
lammps_run lammps &
dem ring360 --start-from "$work/prepared" --set "DEM/Geometry/Wedge angle=360"
wait
mkdir -p "$work/lammps_np2"
cp "$work/lammps/in.granflow" "$work/lammps/data.granflow" "$work/lammps/cg_lammps.prm" \
  "$work/lammps_np2/"
lammps_run lammps_np2 2
dem ring360_t2 --start-from "$work/prepared" --set "DEM/Geometry/Wedge angle=360" \
  --set "DEM/Threads=2"

# 3. The same state in periodic wedges; the cell prepared on its own with the default walls.
dem wedge60 --start-from "$work/prepared" &
dem wedge120 --start-from "$work/prepared" --set "DEM/Geometry/Wedge angle=120"
wait
dem ring_native --set "DEM/Geometry/Wedge angle=360" &
dem wedge60n
wait

# 4. The same coarse-graining for every run, three comparisons.
compare() {
  local name=$1
  shift
  /usr/bin/python3 "$root/scripts/compare_dem_runs.py" --granflow "$granflow" --work "$work" \
    --name "$name" --runs "$@"
}
compare codes lammps ring360 ring360_t2 lammps_np2
compare periodic ring360 wedge60 wedge120
compare walls ring_native ring360 wedge60n lammps
