#!/usr/bin/env bash
# Regenerate the golden references tests/golden/<case>/{summary.json,shear_band.csv} with the
# granflow of BUILD_DIR (default build/). Only after a change that is meant to move results:
# review `git diff tests/golden` and say in the commit message why the numbers moved.
#   tests/golden/regenerate.sh [BUILD_DIR] [CASE...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
shift || true
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  cases=(ring_swirl ring_full ring_closure nonlocal planar)
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for case in "${cases[@]}"; do
  "$build/granflow" solve "$here/$case.prm" --set "Output/Directory=$work/$case"
  mkdir -p "$here/$case"
  python3 "$here/golden_filter.py" "$work/$case/summary.json" --out "$here/$case/summary.json"
  cp "$work/$case/shear_band.csv" "$here/$case/shear_band.csv"
  echo "regenerated tests/golden/$case"
done
