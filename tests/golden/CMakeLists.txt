# Golden-file regression tests (ASPECT style): each case is a small parameter file <case>.prm
# (a few seconds) with stored references <case>/summary.json and <case>/shear_band.csv, compared
# by numdiff (run_case.sh states the tolerances). regenerate.sh rewrites the references.
find_program(GRANFLOW_NUMDIFF numdiff)
if(NOT GRANFLOW_NUMDIFF)
  message(STATUS "numdiff not found: golden-file tests disabled (apt install numdiff)")
  return()
endif()
set(_cases ring_swirl ring_full ring_closure planar)
if(TARGET granflow_nonlocal)
  list(APPEND _cases nonlocal)
endif()
foreach(case ${_cases})
  add_test(NAME golden_${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${CMAKE_BINARY_DIR}/granflow
            ${GRANFLOW_TEST_PYTHON} ${case} ${CMAKE_CURRENT_BINARY_DIR}/output/${case})
  set_tests_properties(golden_${case} PROPERTIES LABELS "golden;solver" TIMEOUT 300
    ENVIRONMENT "GRANFLOW_PLOTS=0")
endforeach()
# The comparison can fail: a 1% larger mu_o must be caught.
add_test(NAME golden_detects_changed_friction
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${CMAKE_BINARY_DIR}/granflow
          ${GRANFLOW_TEST_PYTHON} ring_swirl ${CMAKE_CURRENT_BINARY_DIR}/output/changed solve
          --set "Rheology/Friction/mu_o=0.1515")
set_tests_properties(golden_detects_changed_friction PROPERTIES LABELS "golden;solver"
  TIMEOUT 300 PASS_REGULAR_EXPRESSION "summary.json differs" ENVIRONMENT "GRANFLOW_PLOTS=0")
