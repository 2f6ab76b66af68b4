#!/bin/bash
# A cell so deep (H = 5 m in the R_o = 0.11 m ring) that the band leaves the cell below H/2:
# the solve succeeds, but the heights without a band are reported as such (no number printed
# or written for them), with a reason per height and a count in summary.json.
# usage: no_band.sh GRANFLOW PRM WORK_DIR [--set ENTRY=VALUE ...]
set -u
. "$(dirname "$0")/script_arguments.sh"
fail() { echo "no-band test: $*"; cat "$work/solve.log"; exit 1; }
"$bin" solve "$prm" "$@" --set "Geometry/Filling height=5" --set "Output/Directory=$work/run" \
  > "$work/solve.log" 2>&1 || fail "the solve failed"
cat "$work/solve.log"
grep -q "R_c(H/2) = no band" "$work/solve.log" || fail "R_c(H/2) is not reported as 'no band'"
grep -Eq "R_c\(H/2\) = -" "$work/solve.log" && fail "a negative R_c(H/2) is printed"
grep -Eq "no band at [0-9]+ of [0-9]+ heights" "$work/solve.log" \
  || fail "the count of heights without a band is not printed"
csv=$work/run/shear_band.csv
grep -q "^# units: " "$csv" || fail "shear_band.csv has no units line"
grep -q "^z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,reason$" "$csv" || fail "shear_band.csv header"
# every row: either a band with R_c inside [R_i, R_o] and no reason, or nan and a reason
awk -F, '!/^#/ && !/^z,/ {
  if ($10 == "") { if (!($2 >= 0.0147 && $2 <= 0.110)) { print "band outside the cell: " $0; bad = 1 } }
  else { if ($2 != "nan" || $3 != "nan") { print "no band but numbers: " $0; bad = 1 }; n++ } }
  END { if (n == 0) { print "no height without band"; bad = 1 }; exit bad }' "$csv" \
  || fail "shear_band.csv rows"
grep -Eq '"heights_without_band": [1-9]' "$work/run/summary.json" \
  || fail "summary.json does not count the heights without a band"
grep -q '"R_c_mid_height_m": null' "$work/run/summary.json" \
  || fail "summary.json gives a number for R_c at H/2"
echo "no-band test: ok"
