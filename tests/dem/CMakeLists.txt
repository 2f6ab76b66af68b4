granflow_add_gtest(dem_test SOURCES snapshot_test.cc contact_test.cc liquid_test.cc
  wedge_pressure_test.cc replicate_test.cc contact_law_test.cc checkpoint_test.cc
  LIBRARIES granflow_dem GTest::gtest_main LABEL dem
  DEFINITIONS GRANFLOW_DEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Restart after SIGKILL reproduces the uninterrupted run bit for bit (tiny cell, ~1 min).
add_test(NAME dem_restart_bitwise
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh ${CMAKE_BINARY_DIR}/granflow
    ${CMAKE_SOURCE_DIR}/parameter_files/dem_split_bottom_tiny.prm
    ${CMAKE_CURRENT_BINARY_DIR}/restart_work)
set_tests_properties(dem_restart_bitwise PROPERTIES LABELS dem TIMEOUT 600)

# Bad inputs give clear input errors (exit code 2) naming the parameter.
set(_dem_prm ${CMAKE_SOURCE_DIR}/parameter_files/dem_split_bottom_tiny.prm)
granflow_add_cli_tests(EXIT_CODE 2 LABEL dem COMMAND ${CMAKE_BINARY_DIR}/granflow dem ${_dem_prm} TESTS
  dem_bad_diameters "--set 'DEM/Particles/Minimum diameter=0.004'" "Minimum diameter.*must not exceed"
  dem_bad_wedge_large "--set 'DEM/Geometry/Wedge angle=400'" "Wedge angle.*must be in"
  dem_bad_wedge_zero "--set 'DEM/Geometry/Wedge angle=0'" "Wedge angle.*must be in"
  dem_bad_time_step "--set 'DEM/Time step=1e-4'" "Time step.*too large")
# An absurd particle count is refused before anything is allocated, naming the memory estimate.
granflow_add_cli_test(NAME dem_refuses_what_does_not_fit_in_memory EXIT_CODE 2 LABEL dem
  MATCH "would need about [0-9.]+ GB for about 4[.][0-9]+e[+]09 particles .*'DEM/Particles/Number of particles' = 2000000000.* GB are available"
  COMMAND ${CMAKE_BINARY_DIR}/granflow dem ${_dem_prm}
    --set "DEM/Particles/Number of particles=2000000000"
    --set "DEM/Output directory=${CMAKE_CURRENT_BINARY_DIR}/absurd_count")
granflow_add_cli_test(NAME dem_overlapping_walls EXIT_CODE 2 LABEL dem
  MATCH "Outer radius.*overlap"
  COMMAND ${CMAKE_BINARY_DIR}/granflow dem ${_dem_prm} --set "DEM/Geometry/Split radius=0.021"
    --set "DEM/Geometry/Outer radius=0.022")

# The Table 2.1 dry parameter file runs (shortened) and writes all outputs (~10 s).
add_test(NAME dem_dry_parameter_file_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dry_run_test.sh ${CMAKE_BINARY_DIR}/granflow
    ${CMAKE_SOURCE_DIR}/parameter_files/dem_split_bottom_dry.prm
    ${CMAKE_CURRENT_BINARY_DIR}/dry_run_work)
set_tests_properties(dem_dry_parameter_file_runs PROPERTIES LABELS dem TIMEOUT 300)

# granflow and LAMMPS shear the same exported ring (tiny cell, ~1 min; needs the Debian package
# lammps, installed by scripts/install_dependencies.sh).
find_program(GRANFLOW_LMP NAMES lmp lmp_serial lmp_mpi)
if(NOT GRANFLOW_LMP)
  set(GRANFLOW_LMP lmp)
endif()
add_test(NAME dem_lammps_cross_check
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps_cross_test.sh ${CMAKE_BINARY_DIR}/granflow
    ${GRANFLOW_LMP} ${CMAKE_SOURCE_DIR}/parameter_files/dem_split_bottom_tiny.prm
    ${CMAKE_CURRENT_BINARY_DIR}/lammps_cross_work)
set_tests_properties(dem_lammps_cross_check PROPERTIES LABELS dem TIMEOUT 600 PROCESSORS 2)

# Plots cost a Python start each: only the parameter-file run checks energy.png / torque.png.
granflow_tests_without_plots(dem_dry_parameter_file_runs)
