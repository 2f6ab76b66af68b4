#!/usr/bin/env bash
# Regenerate the Gmsh meshes of meshes/ from their .geo sources (MSH 2.2, ASCII, as granflow reads
# them with deal.II's GridIn). Needs the gmsh executable (Debian package 'gmsh'); granflow itself
# does not: the shipped .msh files are enough to build, test and run.
#   scripts/make_meshes.sh            # all meshes
set -euo pipefail
cd "$(dirname "$0")/../meshes"
if ! command -v gmsh > /dev/null 2>&1; then
  echo "make_meshes.sh: gmsh is not installed (apt-get install gmsh); the shipped .msh files" \
       "in meshes/ are unchanged." >&2
  exit 1
fi
mesh() { # mesh OUTPUT.msh SOURCE.geo [gmsh -setnumber NAME VALUE ...]
  local out=$1 geo=$2
  shift 2
  gmsh -2 -format msh22 -v 2 "$@" "$geo" -o "$out.tmp"
  mv "$out.tmp" "$out"
  echo "make_meshes.sh: wrote meshes/$out"
}
# The thesis cell (split_bottom_dry.prm) and its coarse variant (24 x 10 cells, the tests).
mesh thesis_cell.msh thesis_cell.geo
mesh thesis_cell_coarse.msh thesis_cell.geo -setnumber Nr 24 -setnumber Nz 10
# Fenistein & van Hecke's disk cell (split_bottom_disk.prm) and its coarse variant.
mesh disk_cell.msh disk_cell.geo
mesh disk_cell_coarse.msh disk_cell.geo -setnumber Nr 24 -setnumber Nz 10
