#!/usr/bin/env bash
# Fenistein & van Hecke's 5/2 law in the disk cell: the surface band centre R_c for several filling
# heights H against 1 - R_c/R_s = (H/R_s)^(5/2). One Gmsh mesh per H (meshes/disk_cell.geo,
# needs gmsh), one granflow solve each; prints H, R_c, 1 - R_c/R_s and (H/R_s)^(5/2).
#   benchmarks/solver/disk_five_halves.sh [OUTPUT_DIR]   (default output/disk_five_halves)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-output/disk_five_halves}
granflow=${GRANFLOW:-$root/build/granflow}
command -v gmsh > /dev/null || { echo "disk_five_halves.sh: needs gmsh (apt-get install gmsh)" >&2; exit 1; }
mkdir -p "$out"
echo "H_m,R_c_surface_m,one_minus_Rc_over_Rs,five_halves_law"
for H in 0.017 0.0255 0.034 0.0425; do
  gmsh -2 -format msh22 -v 0 -setnumber H "$H" "$root/meshes/disk_cell.geo" -o "$out/disk_$H.msh"
  "$granflow" solve "$root/parameter_files/split_bottom_disk.prm" --set "Geometry/Filling height=$H" \
    --set "Mesh/File=$out/disk_$H.msh" --set "Output/Directory=$out/H_$H" \
    --set "Output/Write fields=false" --set "Output/Plot=false" --set "Output/Quiet=true" > /dev/null
  python3 - "$out/H_$H/summary.json" "$H" << 'PY'
import json, sys
s = json.load(open(sys.argv[1])); H = float(sys.argv[2]); Rs = s["split_radius_m"]
Rc = s["R_c_surface_m"]
print(f"{H},{Rc:.6f},{1 - Rc / Rs:.5f},{(H / Rs) ** 2.5:.5f}")
PY
done
