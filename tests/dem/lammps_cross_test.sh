#!/usr/bin/env bash
# granflow and LAMMPS shear the same full ring from the same prepared state (tiny cell, 30 deg
# wedge prepared, replicated x12; 0.02 s of shear at 0.2 rev/s, ~1 min): the export runs in
# LAMMPS as written, the importer reads its dumps (normal + tangential contact forces,
# time-averaged velocities), and the two codes agree on the wall torque and on the
# coarse-grained pressure and shear stress (tests/dem/compare_cross.py states the tolerances).
#   lammps_cross_test.sh GRANFLOW LMP PRM WORK
set -euo pipefail
granflow=$1
lmp=$2
prm=$3
work=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
common=(--set "DEM/End time=0.02" --set "DEM/Output/Snapshot interval=0.01"
  --set "DEM/Output/Energy interval=0.001" --set "DEM/Output/Checkpoint interval=0")

# prepare the wedge; export the full ring
"$granflow" dem "$prm" "${common[@]}" --set "DEM/Output directory=$work/wedge" \
  --export-lammps "$work/lammps" > "$work/prepare.log" 2>&1
grep -q "^run " "$work/lammps/in.granflow"

# LAMMPS on 2 ranks with the deck's balanced grid, and granflow on the replicated ring
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
(cd "$work/lammps" && mpirun -np 2 --oversubscribe "$lmp" -in in.granflow -log log.lammps \
  -screen none)
grep -q "Total wall time" "$work/lammps/log.lammps"
"$granflow" dem "$prm" "${common[@]}" --start-from "$work/wedge" \
  --set "DEM/Geometry/Wedge angle=360" --set "DEM/Output directory=$work/ring" \
  > "$work/ring.log" 2>&1

# a wedge that is not a whole multiple of the prepared one is an input error naming the entry
set +e
"$granflow" dem "$prm" "${common[@]}" --start-from "$work/wedge" \
  --set "DEM/Geometry/Wedge angle=45" --set "DEM/Output directory=$work/wedge45" \
  > "$work/wedge45.log" 2>&1
code=$?
set -e
if [ $code -ne 2 ] || ! grep -q "Wedge angle' = 45.*whole multiple.*(30" "$work/wedge45.log"; then
  echo "--start-from with a 45 deg wedge from a 30 deg run: exit $code, expected 2 and a message:"
  cat "$work/wedge45.log"
  exit 1
fi

# coarse-grain the last snapshot of each the same way
cat > "$work/cg_ring.prm" << EOF
subsection Input
  set Format         = granflow
  set Snapshot files = $work/ring/snapshots/snapshot_*.h5
  set Start time     = 0.015
end
subsection Material
  set Contact stiffness = 120
end
subsection Output
  set Directory = $work/cg_ring
end
EOF
"$granflow" cg "$work/cg_ring.prm" > "$work/cg_ring.log"
"$granflow" cg "$work/lammps/cg_lammps.prm" \
  --set "Input/Particle file=$work/lammps/particles.dump" \
  --set "Input/Contact file=$work/lammps/contacts.dump" --set "Input/Start time=0.015" \
  --set "Output/Directory=$work/cg_lammps" > "$work/cg_lammps.log"
/usr/bin/python3 "$here/compare_cross.py" "$work"
