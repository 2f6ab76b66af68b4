# granflow study end to end on the tiny cell (study_test.py says what it asserts): the shipped
# calibrate_and_predict_tiny.prm from a copy of the repository layout, then a second invocation
# that must reuse every step, then a runs table that disagrees with a finished DEM run.
add_test(NAME study_tiny_chain
  COMMAND ${GRANFLOW_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study_test.py
          ${CMAKE_BINARY_DIR}/granflow ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tiny)
set_tests_properties(study_tiny_chain PROPERTIES LABELS "study;pipeline" TIMEOUT 1500
  ENVIRONMENT "GRANFLOW_PLOTS=0")
granflow_add_cli_test(NAME study_print_parameters EXIT_CODE 0 LABEL study
  MATCH "Nonlocal band run" COMMAND ${CMAKE_BINARY_DIR}/granflow study --print-parameters)
# The tiny study with the --set arguments after MATCH: refused with exit 2 and MATCH.
function(study_bad_input NAME MATCH)
  granflow_add_cli_test(NAME ${NAME} EXIT_CODE 2 LABEL study MATCH "${MATCH}"
    COMMAND ${CMAKE_BINARY_DIR}/granflow study
            ${CMAKE_SOURCE_DIR}/parameter_files/calibrate_and_predict_tiny.prm ${ARGN}
            --set "Study/Output directory=${CMAKE_CURRENT_BINARY_DIR}/bad")
endfunction()
study_bad_input(study_bad_role "line 2: role 'fitted' is not one of fit \\| heldout"
  --set "Study/Runs table=${CMAKE_CURRENT_SOURCE_DIR}/data/bad_role_runs.csv")
study_bad_input(study_bad_dem_value "line 2 \\(run 'a'\\):.*Rotation frequency"
  --set "Study/Runs table=${CMAKE_CURRENT_SOURCE_DIR}/data/bad_dem_value_runs.csv")
study_bad_input(study_bad_excluded_run "Study/Exclude runs': 'r9' is not the name of a run"
  --set "Study/Exclude runs=r9")
