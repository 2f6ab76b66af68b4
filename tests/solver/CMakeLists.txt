# Continuum solver: verification (Couette, manufactured solution, Jacobian), regression against a
# fine-mesh reference, physics sanity, MPI, bad input.
add_executable(solver_test solver_test.cc)
target_link_libraries(solver_test granflow_solver GTest::gtest)
target_compile_definitions(solver_test PRIVATE
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
deal_ii_setup_target(solver_test)
gtest_discover_tests(solver_test PROPERTIES LABELS solver DISCOVERY_TIMEOUT 60)

find_program(GRANFLOW_MPIEXEC NAMES mpirun mpiexec)
if(GRANFLOW_MPIEXEC)
  add_test(NAME solver_mpi_two_ranks
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            $<TARGET_FILE:solver_test> --gtest_filter=Mpi.*)
  set_tests_properties(solver_mpi_two_ranks PROPERTIES LABELS solver TIMEOUT 120)
  add_test(NAME solver_cli_solve_two_ranks
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            ${CMAKE_BINARY_DIR}/granflow solve ${CMAKE_SOURCE_DIR}/parameter_files/refinement_study.prm
            --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/cli_two_ranks"
            --set "Output/Quiet=true")
  set_tests_properties(solver_cli_solve_two_ranks PROPERTIES LABELS solver TIMEOUT 120)
endif()

# Command line: the main job runs; bad input exits 2 naming the parameter; no convergence exits 3.
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(O ${CMAKE_CURRENT_BINARY_DIR}/output)
granflow_add_cli_test(NAME solver_cli_solve_dry EXIT_CODE 0 LABEL solver
  MATCH "converged in [0-9]+ Newton steps"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Output/Directory=${O}/cli_dry")
granflow_add_cli_test(NAME solver_cli_refine EXIT_CODE 0 LABEL solver
  MATCH "converged"
  COMMAND ${G} refine ${P}/refinement_study.prm --levels 2 --set "Output/Directory=${O}/cli_refine"
          --set "Output/Write fields=false")
granflow_add_cli_test(NAME solver_cli_split_outside EXIT_CODE 2 LABEL solver
  MATCH "Geometry/Split radius"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Geometry/Split radius=0.12"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME solver_cli_split_inside EXIT_CODE 2 LABEL solver
  MATCH "Geometry/Split radius"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Geometry/Split radius=0.01"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME solver_cli_height_zero EXIT_CODE 2 LABEL solver
  MATCH "Geometry/Filling height"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Geometry/Filling height=0"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME solver_cli_negative_stiffness EXIT_CODE 2 LABEL solver
  MATCH "Contact stiffness"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Rheology/Material/Contact stiffness=-120"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME solver_cli_zero_regularization EXIT_CODE 2 LABEL solver
  MATCH "Strain rate floor"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Rheology/Regularization/Strain rate floor=0"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME solver_cli_not_converged EXIT_CODE 3 LABEL solver
  MATCH "did not converge.*Try"
  COMMAND ${G} solve ${P}/refinement_study.prm --set "Nonlinear solver/Maximum iterations=1"
          --set "Output/Directory=${O}/not_converged_cli")
granflow_tests_without_plots()
