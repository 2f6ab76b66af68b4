#!/bin/bash
# The D_liq fit (scripts/fit_liquid_diffusivity.py) recovers a known D_liq from synthetic data:
# the continuum model with D_liq = 3e-5 m^2 on a coarse mesh stands in for the DEM liquid_front.csv
# and liquid_profiles.csv; both the profile fit and the front fit must find it.
# usage: fit_synthetic_test.sh GRANFLOW SOURCE_DIR WORK_DIR
set -euo pipefail
granflow=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work/dem"
common=(--set "Cell/Width=0.066" --set "Cell/Height=0.0176" --set "Shear band/Source=prescribed"
        --set "Shear band/Velocity jump=0.005339663" --set "Shear band/Top width=0.0088"
        --set "Shear band/Width exponent=0.6" --set "Migration/Initial liquid density=0.005"
        --set "Time/End time=6" --set "Time/Time step=0.05" --set "Time/Output interval=0.25"
        --set "Mesh/Cells across=66" --set "Mesh/Cells vertical=16"
        --set "Output/Front heights=0.008, 0.012" --set "Output/Samples across=265"
        --set "Output/Write fields=false"
        --set "Output/Plot=false" --set "Output/Quiet=true")
"$granflow" migrate "$source/parameter_files/migrate_planar.prm" "${common[@]}" \
  --set "Migration/Liquid diffusivity=3e-5" --set "Output/Directory=$work/synthetic" > /dev/null
cp "$work/synthetic/liquid_front.csv" "$work/synthetic/liquid_profiles.csv" "$work/dem/"
# both residuals: the liquid density profiles (default, Sec. 6.3.1) and the fronts x_c(t)
for mode in profiles fronts; do
  out=$(/usr/bin/python3 "$source/scripts/fit_liquid_diffusivity.py" --dem "$work/dem" \
    --granflow "$granflow" --migrate "$source/parameter_files/migrate_planar.prm" \
    --out "$work/fit_$mode" --fit-to $mode --t-min 1 --initial 1e-5 --top-width 0.0088 \
    --exponent 0.6 --q0 0.005 --time-step 0.05 --cells 66,16 --no-plot)
  echo "$out"
  d=$(awk -F, 'NR == 3 {print $1}' "$work/fit_$mode/d_liq_fit.csv")
  rel=$(awk -F, 'NR == 6 {print $3}' "$work/fit_$mode/d_liq_fit.csv")
  echo "$mode: fitted D_liq = $d (true 3e-5), largest relative front difference $rel"
  awk -v d="$d" 'BEGIN { r = d / 3e-5 - 1; if (r < 0) r = -r; exit !(r < 1e-3) }' \
    || { echo "FAIL ($mode): fitted D_liq $d differs from 3e-5 by more than 0.1 %"; exit 1; }
  awk -v r="$rel" 'BEGIN { exit !(r < 1e-3) }' \
    || { echo "FAIL ($mode): fitted fronts differ by $rel"; exit 1; }
done
echo "PASS"
