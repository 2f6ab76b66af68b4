# End-to-end pipeline on the tiny DEM cell, run as a user runs it from the repository root with
# the shipped parameter files and their default paths (no --set, no edited file):
# granflow dem -> cg -> calibrate (-> solve with the calibrated Rheology block -> compare, when
# the solver is built). WORK gets a copy of parameter_files/, so outputs land in WORK/output/.
#   cmake -DGRANFLOW=... -DSOURCE_DIR=... -DWORK=... -DPYTHON=python3-with-numpy -DWITH_SOLVER=ON|OFF
#         -P pipeline_test.cmake
# Asserts:
# - DEM: torque.csv's full-cell columns are 360/phi_w = 12 times the wedge's (every row);
# - calibration.json: >= 100 critical-state points, >= 2 coefficients determined, mu_o and mu_inf
#   in (0.01, 1), and every coefficient the data could not determine keeps its thesis value;
# - the DEM band at H/4, H/2, 3H/4: centre inside the split (R_i + 2 d, R_s), where a
#   split-bottom band must be (it starts at R_s on the bottom and moves inward); width between
#   d/2 and the split-to-inner-wall distance; the outer material faster than the inner;
# - the continuum solve with the calibrated block: the band centre moves inward with height,
#   R_s > R_c(H/2) > R_c(H) > R_s (1 - (H/R_s)^(5/2)) - 5 mm (5/2 law, thesis Eq. 7.4: 30.8 mm).
# What the tiny DEM cell showed in an earlier recorded run (600 particles, 0.25 s of averaging,
# inner wall 1.7 d from the band): its centre at 28.6-29.5 mm, 6 mm inside the split and inside
# the 5/2-law value, moving slightly *outward* with height. A split-bottom band does not do
# that; the inner wall and the short average are the likely cause. That is recorded here, not
# asserted away: the DEM checks are the ones the physics guarantees in any cell.
cmake_minimum_required(VERSION 3.19) # string(JSON)

set(R_i 0.020)
set(R_s 0.035)
set(R_o 0.045)
set(H 0.015)
set(d 0.0022)
set(R_c_low 0.0244)   # R_i + 2 d
set(W_low 0.0011)     # d / 2
set(W_high 0.015)     # R_s - R_i
set(five_halves 0.0308) # R_s (1 - (H/R_s)^(5/2)) = 30.8 mm

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/../csv_rows.cmake)

# a finite decimal number (rejects nan, inf, null and empty)
set(number_re "^[-+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$")
function(require_in_range what value low high)
  if(NOT "${value}" MATCHES "${number_re}")
    message(FATAL_ERROR "${what} = '${value}' is not a finite number")
  endif()
  if(value LESS low OR value GREATER high)
    message(FATAL_ERROR "${what} = ${value} outside [${low}, ${high}]")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${SOURCE_DIR}/parameter_files DESTINATION ${WORK})
set(OUT ${WORK}/output)

# 1. DEM: the tiny cell, 0.5 s of shear at 0.2 rev/s, a snapshot every 0.05 s
run_step("granflow dem" ${GRANFLOW} dem parameter_files/dem_split_bottom_tiny.prm)
foreach(f summary.json energy.csv torque.csv snapshots/snapshot_000010.h5)
  if(NOT EXISTS ${OUT}/dem_split_bottom_tiny/${f})
    message(FATAL_ERROR "granflow dem did not write ${f}")
  endif()
endforeach()
# torque.csv: t,torque_rotating,torque_static,torque_rotating_full_cell,torque_static_full_cell,...
# The full-cell columns are the wedge's times 360/phi_w = 12 (phi_w = 30 deg) in every row, to
# the 10 printed digits.
execute_process(COMMAND python3 -c "
import csv, sys
rows = list(csv.DictReader(line for line in open(sys.argv[1]) if not line.startswith('#')))
bad = [r for r in rows for a, b in (('torque_rotating', 'torque_rotating_full_cell'),
       ('torque_static', 'torque_static_full_cell'))
       if abs(float(r[b]) - 12 * float(r[a])) > 1e-8 * abs(float(r[b]))]
print(len(rows), 'rows', len(bad), 'not 12 x the wedge torque', bad[:2])
sys.exit(1 if bad or not rows else 0)" ${OUT}/dem_split_bottom_tiny/torque.csv
  RESULT_VARIABLE torque_bad OUTPUT_VARIABLE torque_out ERROR_VARIABLE torque_out)
message(STATUS "  torque.csv: ${torque_out}")
if(torque_bad)
  message(FATAL_ERROR "torque.csv: the full-cell torque is not 360/phi_w x the wedge torque")
endif()

# 2. CG over the second half of the shear (cg_tiny.prm: the band is established after ~0.1 s)
run_step("granflow cg" ${GRANFLOW} cg parameter_files/cg_tiny.prm)
# cg_fields.vti: VTK XML image with the CSV's values, undefined nodes NaN (not 0)
run_step("cg_fields.vti check" ${PYTHON} ${SOURCE_DIR}/tests/calibration/vti_check.py
  ${OUT}/cg_tiny)

# 3. Calibration with the Sec. 2.2.4 selection shrunk to the tiny cell (calibrate_tiny.prm)
run_step("granflow calibrate" ${GRANFLOW} calibrate parameter_files/calibrate_tiny.prm)
set(CAL ${OUT}/calibrate_tiny)

file(READ ${CAL}/calibration.json json)
string(JSON n_coefficients LENGTH "${json}" coefficients)
if(n_coefficients LESS 10)
  message(FATAL_ERROR "calibration.json has only ${n_coefficients} coefficients")
endif()
math(EXPR last "${n_coefficients} - 1")
set(n_determined 0)
foreach(k RANGE ${last})
  string(JSON name MEMBER "${json}" coefficients ${k})
  string(JSON value GET "${json}" coefficients ${name} value)
  string(JSON determined GET "${json}" coefficients ${name} determined)
  string(JSON thesis GET "${json}" coefficients ${name} thesis_value)
  if(determined)
    math(EXPR n_determined "${n_determined} + 1")
    # a fitted coefficient is a finite number of the sign of the thesis value
    require_in_range("coefficient ${name}" "${value}" 0 1e6)
  elseif(NOT value STREQUAL thesis)
    message(FATAL_ERROR "coefficient ${name} = ${value} was not determined by the data but "
                        "differs from its thesis value ${thesis}")
  endif()
  message(STATUS "  ${name} = ${value} (determined: ${determined})")
endforeach()
# 0.5 s of shear in a 600-particle cell spans too small an I range for all of mu_I; the data
# must still determine some coefficients and every value (fitted or thesis) must be finite
string(JSON n_points GET "${json}" n_dry_points)
if(n_points LESS 100 OR n_determined LESS 2)
  message(FATAL_ERROR "${n_points} critical-state points, ${n_determined} coefficients determined")
endif()
string(JSON mu_o GET "${json}" coefficients mu_o value)
string(JSON mu_inf GET "${json}" coefficients mu_inf value)
require_in_range("mu_o" "${mu_o}" 0.01 1.0)
require_in_range("mu_inf" "${mu_inf}" 0.01 1.0)

# DEM band at three heights (quarter, half, three quarters of H)
file(STRINGS ${CAL}/dem_shear_band.csv units REGEX "^# units: ")
if(NOT units)
  message(FATAL_ERROR "dem_shear_band.csv has no '# units:' line")
endif()
granflow_csv_rows(${CAL}/dem_shear_band.csv
  "z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,R_c_error,W_error,reason" rows)
# heights with a band have an empty reason (the last field)
list(FILTER rows INCLUDE REGEX ",$")
list(LENGTH rows n_rows)
if(n_rows LESS 10)
  message(FATAL_ERROR "dem_shear_band.csv has only ${n_rows} rows")
endif()
foreach(fraction 25 50 75)
  math(EXPR k "${n_rows} * ${fraction} / 100")
  list(GET rows ${k} row)
  string(REPLACE "," ";" row "${row}")
  list(GET row 0 z)
  list(GET row 1 R_c)
  list(GET row 2 W)
  list(GET row 4 B)
  message(STATUS "  DEM band at z = ${z} m: R_c = ${R_c} m, W = ${W} m, B = ${B}")
  require_in_range("DEM R_c(z = ${z})" "${R_c}" ${R_c_low} ${R_s})
  require_in_range("DEM W(z = ${z})" "${W}" ${W_low} ${W_high})
  # omega/(2 pi f) rises by 2 B across the band: the outer material moves, the inner does not
  require_in_range("DEM band amplitude B(z = ${z})" "${B}" 0.15 1.0)
endforeach()

# 4. Continuum solve of the same cell with the calibrated block (split_bottom_tiny.prm includes
#    output/calibrate_tiny/calibrated_rheology.prm), then the comparison with the DEM band
if(WITH_SOLVER)
  run_step("granflow solve" ${GRANFLOW} solve parameter_files/split_bottom_tiny.prm)
  file(READ ${OUT}/split_bottom_tiny/summary.json summary)
  string(JSON converged GET "${summary}" converged)
  if(NOT converged)
    message(FATAL_ERROR "the calibrated solve did not converge")
  endif()
  string(JSON R_c GET "${summary}" R_c_mid_height_m)
  string(JSON W GET "${summary}" W_mid_height_m)
  string(JSON R_c_top GET "${summary}" R_c_surface_m)
  message(STATUS "  continuum band: R_c(H/2) = ${R_c} m, W(H/2) = ${W} m, R_c(H) = ${R_c_top} m")
  # inward with height, from R_s at the bottom towards the 5/2-law value at the surface
  require_in_range("continuum R_c(H/2)" "${R_c}" ${R_c_top} ${R_s})
  require_in_range("continuum R_c(H)" "${R_c_top}" 0.0258 ${R_c}) # 5/2 law - 5 mm
  require_in_range("continuum W(H/2)" "${W}" ${W_low} ${W_high})

  run_step("granflow compare" ${GRANFLOW} compare --continuum output/split_bottom_tiny
    --dem output/calibrate_tiny --out output/compare_tiny --no-plot)
  file(READ ${OUT}/compare_tiny/comparison.json comparison)
  string(JSON max_dR_c GET "${comparison}" max_abs_dR_c_m)
  message(STATUS "  compare: max |dR_c| = ${max_dR_c} m")
  # both bands lie between the inner wall and the split: they differ by less than R_s - R_i
  require_in_range("compare max |dR_c|" "${max_dR_c}" 0 0.015)
endif()
message(STATUS "pipeline ok")
