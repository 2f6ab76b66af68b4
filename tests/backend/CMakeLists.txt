# Both linear-algebra backends give the same solves. In a PETSc build (-DGRANFLOW_USE_PETSC=ON)
# configured with -DGRANFLOW_BACKEND_REFERENCE=<granflow executable of a Trilinos build>, the
# default dry solve (parameter_files/split_bottom_dry.prm, swirl model: CG + ML vs CG +
# BoomerAMG) and a full-model solve (tests/golden/ring_full.prm, one global refinement, 7.1e3
# DoFs: FGMRES with the block preconditioner, ML vs BoomerAMG on the velocity block) run with
# both executables, and torques, band centres and widths agree to 1e-8 relative (1e-6%). Both
# Newton iterations stop at residual ratios below 1e-9 (swirl 1e-11), so only round-off and the
# linear-solver tolerances separate them (seen: torques 6e-14 / 3e-12, band centres <= 6e-11,
# widths <= 1.9e-9 relative); a different discretization or rheology moves the torque by far
# more (one mesh level: 3.5e-4 relative). The tests match the solve's first line (it names the
# backend), which a quiet run does not print: the full case sets Output/Quiet=false.
# scripts/run_petsc_tests.sh sets this up (CI); label petsc.
set(GRANFLOW_BACKEND_REFERENCE "" CACHE FILEPATH
  "granflow executable of a Trilinos build: the PETSc build's backend tests compare with it")
if(NOT GRANFLOW_USE_PETSC)
  return()
endif()
if(NOT GRANFLOW_BACKEND_REFERENCE)
  message(STATUS "tests/backend: no GRANFLOW_BACKEND_REFERENCE (a Trilinos build's granflow): "
                 "the PETSc-vs-Trilinos comparison tests are not added")
  return()
endif()

set(_G ${CMAKE_BINARY_DIR}/granflow)
set(_O ${CMAKE_CURRENT_BINARY_DIR}/output)
set(_cases dry full)
set(_dry_prm ${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_dry.prm)
set(_dry_options --set "Output/Write fields=false")
set(_dry_model "swirl")
set(_full_prm ${CMAKE_SOURCE_DIR}/tests/golden/ring_full.prm)
set(_full_options --set "Mesh/Global refinements=1" --set "Output/Quiet=false")
set(_full_model "full")
foreach(case ${_cases})
  set(_ref ${_O}/${case}_trilinos/summary.json)
  set(_run ${_O}/${case}_petsc/summary.json)
  granflow_add_number_test(NAME backend_${case}_trilinos_reference LABEL petsc
    CHECKS --match "Trilinos linear algebra" --match "${_${case}_model} mode"
    COMMAND ${GRANFLOW_BACKEND_REFERENCE} solve ${_${case}_prm} ${_${case}_options}
            --set "Output/Directory=${_O}/${case}_trilinos")
  set_tests_properties(backend_${case}_trilinos_reference PROPERTIES TIMEOUT 300
    FIXTURES_SETUP backend_${case}_reference)
  set(_checks)
  foreach(key torque_rotating_Nm torque_static_Nm R_c_mid_height_m R_c_surface_m
          W_mid_height_m W_surface_m)
    list(APPEND _checks --same json:${_run}:${key} json:${_ref}:${key} 1e-6%)
  endforeach()
  granflow_add_number_test(NAME backend_${case}_petsc_equals_trilinos LABEL petsc
    CHECKS --match "PETSc linear algebra" --match "${_${case}_model} mode"
      --same json:${_run}:n_dofs json:${_ref}:n_dofs 0 ${_checks}
    COMMAND ${_G} solve ${_${case}_prm} ${_${case}_options}
            --set "Output/Directory=${_O}/${case}_petsc")
  set_tests_properties(backend_${case}_petsc_equals_trilinos PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED backend_${case}_reference)
endforeach()
granflow_tests_without_plots()
