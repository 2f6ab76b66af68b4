# granflow sweep: one solve per value, failures recorded, sweep.csv complete.
find_program(GRANFLOW_PYTHON3 NAMES python3 REQUIRED)
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(O ${CMAKE_CURRENT_BINARY_DIR})
# Coarse mesh: the sweep machinery is under test here, not the solver's accuracy.
set(COARSE --set "Mesh/Radial cells=24" --set "Mesh/Vertical cells=10" --set "Mesh/Split refinements=1"
           --set "Output/Write fields=false" --set "Output/Quiet=true")

add_test(NAME sweep_filling_height
  COMMAND ${G} sweep ${P}/sweep_filling_height.prm --param "Geometry/Filling height"
          --values 0.02,0.03,0.04 --out ${O}/filling_height ${COARSE})
add_test(NAME sweep_filling_height_table
  COMMAND ${GRANFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py
          ${O}/filling_height/sweep.csv 3 111 R_c_surface_decreasing)
set_tests_properties(sweep_filling_height_table PROPERTIES DEPENDS sweep_filling_height)

# A point that cannot converge (one Newton step allowed) is recorded as failed; the next runs.
add_test(NAME sweep_failed_point
  COMMAND ${G} sweep ${P}/split_bottom_dry.prm --param "Nonlinear solver/Maximum iterations"
          --values 1,50 --out ${O}/failed_point ${COARSE})
add_test(NAME sweep_failed_point_table
  COMMAND ${GRANFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py
          ${O}/failed_point/sweep.csv 2 01 --png)
set_tests_properties(sweep_failed_point_table PROPERTIES DEPENDS sweep_failed_point)

granflow_add_cli_test(NAME sweep_bad_value EXIT_CODE 2 LABEL sweep
  MATCH "'Geometry/Filling height'.*-0\\.01"
  COMMAND ${G} sweep ${P}/split_bottom_dry.prm --param "Geometry/Filling height"
          --values 0.02,-0.01 --out ${O}/bad)
granflow_add_cli_test(NAME sweep_unknown_parameter EXIT_CODE 2 LABEL sweep
  MATCH "unknown parameter 'Geometry/Height'"
  COMMAND ${G} sweep ${P}/split_bottom_dry.prm --param "Geometry/Height" --values 0.02 --out ${O}/bad)
set_tests_properties(sweep_filling_height sweep_filling_height_table sweep_failed_point
  sweep_failed_point_table PROPERTIES LABELS sweep)
granflow_tests_without_plots(sweep_failed_point)
