# The fit of the NGF amplitude A in granflow calibrate recovers a known A:
#   1. granflow solve (NGF, A = 0.6, coarse mesh, fast calibration cell at 0.2 rev/s; friction
#      floor delta_0 = 1e-3, without which the coarse-mesh Newton iteration stalls at A = 0.3)
#      -> shear_band.csv
#   2. make_ngf_band_cg: a synthetic cg run with that band, broadened by a Gaussian kernel of
#      w = 1.1 mm (W_cg = sqrt(W^2 + 2 w^2)) and 0.002 noise on omega
#   3. granflow calibrate with Nonlocal fit enabled, starting at A = 0.3
# Asserts: A within 2 % of 0.6, a finite standard error, the fit converged, A in
# calibrated_rheology.prm, nonlocal_width_fit.csv with one row per fitted height.
#   cmake -DGRANFLOW=... -DGENERATOR=... -DSOURCE_DIR=... -DWORK=... -P nonlocal_fit_test.cmake
cmake_minimum_required(VERSION 3.19) # string(JSON)

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(P ${SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm)

run_step("granflow solve (A = 0.6)" ${GRANFLOW} solve ${P}
  --set "Geometry/Inner radius=0.03" --set "Geometry/Outer radius=0.11"
  --set "Geometry/Split radius=0.085" --set "Geometry/Filling height=0.03"
  --set "Operating conditions/Rotation frequency=0.2"
  --set "Mesh/Radial cells=24" --set "Mesh/Vertical cells=10" --set "Mesh/Split refinements=1"
  --set "Nonlocal solver/Friction floor=1e-3"
  --set "Nonlocal solver/Continuation start friction floor=1e-3"
  --set "Rheology/Nonlocal/A=0.6" --set "Output/Shear band heights=60"
  --set "Output/Write fields=false" --set "Output/Write HDF5=false" --set "Output/Quiet=true"
  --set "Output/Directory=truth")
run_step("make_ngf_band_cg" ${GENERATOR} truth/shear_band.csv 0.0011 ngf_cg)
run_step("granflow calibrate (Nonlocal fit)" ${GRANFLOW} calibrate
  ${SOURCE_DIR}/tests/calibration/data/calibrate_ngf_synthetic.prm
  --set "Input/Dry runs=ngf_cg" # written here: relative to the working directory with --set
  --set "Nonlocal fit/Continuum parameter file=${P}")
message(STATUS "${step_output}")

file(READ ${WORK}/ngf_calibration/calibration.json json)
string(JSON A GET "${json}" nonlocal_fit A)
string(JSON A_error GET "${json}" nonlocal_fit standard_error)
string(JSON converged GET "${json}" nonlocal_fit converged)
string(JSON n_solves GET "${json}" nonlocal_fit n_solves)
string(JSON n_points GET "${json}" nonlocal_fit n_points)
string(JSON wall GET "${json}" nonlocal_fit wall_time_s)
message(STATUS "A = ${A} +- ${A_error} (true 0.6), ${n_points} heights, ${n_solves} solves, "
               "${wall} s, converged: ${converged}")
if(NOT converged)
  message(FATAL_ERROR "the fit of A did not converge")
endif()
if(NOT (A GREATER 0.588 AND A LESS 0.612))
  message(FATAL_ERROR "A = ${A} is not within 2 % of 0.6")
endif()
if(NOT (A_error GREATER 0 AND A_error LESS 0.05))
  message(FATAL_ERROR "standard error of A = ${A_error} not in (0, 0.05)")
endif()
if(n_points LESS 20)
  message(FATAL_ERROR "only ${n_points} heights fitted")
endif()

file(READ ${WORK}/ngf_calibration/calibrated_rheology.prm block)
if(NOT block MATCHES "subsection Nonlocal\n    set Local law = mu\\(I\\)\n.*set A         = 0\\.[56]")
  message(FATAL_ERROR "calibrated_rheology.prm lacks the fitted A:\n${block}")
endif()
file(STRINGS ${WORK}/ngf_calibration/nonlocal_width_fit.csv rows REGEX "^[0-9]")
file(STRINGS ${WORK}/ngf_calibration/nonlocal_width_fit.csv header REGEX "^z,")
list(LENGTH rows n_rows)
if(NOT header STREQUAL "z,W_DEM,sigma_W,W_NGF,W_NGF_solver,normalized_residual"
   OR NOT n_rows EQUAL n_points)
  message(FATAL_ERROR "nonlocal_width_fit.csv: header '${header}', ${n_rows} rows")
endif()
message(STATUS "nonlocal fit ok")
