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

# `granflow refine` for every cell x flow model: two levels of the nonlocal and the planar
# golden cases. Level 0 is the golden solve itself (torque / wall force to 1e-8 relative); one
# global refinement moves it by less than 2% (observed: nonlocal 0.56%, planar 0.80%).
foreach(case nonlocal planar)
  if(case STREQUAL nonlocal AND NOT TARGET granflow_nonlocal)
    continue()
  endif()
  if(case STREQUAL planar)
    set(_key wall_force_positive_N_per_m)
  else()
    set(_key torque_rotating_Nm)
  endif()
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/output/refine_${case})
  granflow_add_number_test(NAME golden_refine_${case} LABEL "golden;solver"
    CHECKS --match "refine: level 2 / 2 done"
      --same json:${_out}/level_0/summary.json:${_key}
             json:${CMAKE_CURRENT_SOURCE_DIR}/${case}/summary.json:${_key} 1e-6%
      --same csv:${_out}/refinement.csv:torque:0 csv:${_out}/refinement.csv:torque:1 2%
    COMMAND ${CMAKE_BINARY_DIR}/granflow refine ${CMAKE_CURRENT_SOURCE_DIR}/${case}.prm
            --levels 2 --set "Output/Directory=${_out}")
  set_tests_properties(golden_refine_${case} PROPERTIES TIMEOUT 300)
endforeach()

# 'Flow model' replaced 'Mode' and 'Rheology/Model = nonlocal': files of earlier versions give the
# same results (to the golden tolerance) with a deprecation note; contradictions and unknown
# names are input errors naming the entry and the allowed values.
set(_G ${CMAKE_BINARY_DIR}/granflow)
set(_S ${CMAKE_CURRENT_SOURCE_DIR})
set(_O ${CMAKE_CURRENT_BINARY_DIR}/output)
granflow_add_number_test(NAME golden_deprecated_mode_full LABEL "golden;solver"
  CHECKS --match "'Mode = full' is deprecated.*'set Flow model = full'"
    --same json:${_O}/deprecated_mode/summary.json:torque_rotating_Nm
           json:${_S}/ring_full/summary.json:torque_rotating_Nm 1e-6%
  COMMAND ${_G} solve ${_S}/ring_full.prm --set "Flow model=" --set "Mode=full"
          --set "Output/Directory=${_O}/deprecated_mode")
if(TARGET granflow_nonlocal)
  granflow_add_number_test(NAME golden_deprecated_model_nonlocal LABEL "golden;solver"
    CHECKS --match "'Rheology/Model = nonlocal' is deprecated.*'set Flow model = nonlocal'"
      --same json:${_O}/deprecated_nonlocal/summary.json:torque_rotating_Nm
             json:${_S}/nonlocal/summary.json:torque_rotating_Nm 1e-6%
    COMMAND ${_G} solve ${_S}/nonlocal.prm --set "Flow model="
            --set "Output/Directory=${_O}/deprecated_nonlocal")
endif()
granflow_add_cli_tests(EXIT_CODE 2 LABEL solver COMMAND ${_G} solve
  AFTER --set "Output/Directory=${_O}/bad" TESTS
  solver_cli_flow_model_unknown "'${_S}/ring_swirl.prm' --set 'Flow model=turbulent'"
  "'Flow model' = 'turbulent' is not one of the allowed values: swirl [|] full [|] nonlocal"
  solver_cli_flow_model_contradicts_mode "'${_S}/ring_swirl.prm' --set 'Flow model=swirl' --set Mode=full"
  "'Mode' = full contradicts 'Flow model' = swirl"
  solver_cli_flow_model_nonlocal_planar "'${_S}/planar.prm' --set 'Flow model=nonlocal'"
  "'Flow model' = nonlocal is not available with 'Cell' = planar")
