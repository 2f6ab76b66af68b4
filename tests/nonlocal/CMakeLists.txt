# Nonlocal granular fluidity: planar shear against the analytic two-zone solution, mesh
# convergence of the split-bottom band width, the ready parameter file.
add_executable(nonlocal_solve nonlocal_solve.cc)
target_link_libraries(nonlocal_solve granflow_nonlocal)
deal_ii_setup_target(nonlocal_solve)

granflow_add_gtest(nonlocal_test SOURCES nonlocal_test.cc
  LIBRARIES granflow_nonlocal GTest::gtest LABEL nonlocal
  DEFINITIONS GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
              GRANFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

# The ready parameter file converges and reports a band (driver of the library function).
granflow_add_cli_test(NAME nonlocal_prm_solve EXIT_CODE 0 LABEL nonlocal
  MATCH "nonlocal converged in [0-9]+ Newton steps"
  COMMAND $<TARGET_FILE:nonlocal_solve> ${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm
          --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/prm"
          --set "Output/Write HDF5=false")
granflow_add_cli_test(NAME nonlocal_bad_fluidity_floor EXIT_CODE 2 LABEL nonlocal
  MATCH "Nonlocal solver/Fluidity floor"
  COMMAND $<TARGET_FILE:nonlocal_solve> ${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm
          --set "Nonlocal solver/Fluidity floor=0"
          --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/bad")

# Two MPI ranks (distributed mesh, gathered direct solve): the same run as nonlocal_prm_solve,
# and the same results: torque and band at H/2 and at the surface agree with the one-rank run
# to 1e-6 relative (both converge to the Newton tolerance; only the summation order differs).
set_tests_properties(nonlocal_prm_solve PROPERTIES FIXTURES_SETUP nonlocal_one_rank)
find_program(GRANFLOW_NONLOCAL_MPIEXEC NAMES mpirun mpiexec)
if(GRANFLOW_NONLOCAL_MPIEXEC)
  granflow_two_rank_checks(_checks ${CMAKE_CURRENT_BINARY_DIR}/output/prm/summary.json
                           ${CMAKE_CURRENT_BINARY_DIR}/output/prm_two_ranks/summary.json)
  granflow_add_number_test(NAME nonlocal_prm_solve_two_ranks LABEL nonlocal CHECKS ${_checks}
    COMMAND ${GRANFLOW_NONLOCAL_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            $<TARGET_FILE:nonlocal_solve> ${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm
            --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/prm_two_ranks"
            --set "Output/Quiet=true" --set "Output/Write HDF5=false")
  set_tests_properties(nonlocal_prm_solve_two_ranks PROPERTIES TIMEOUT 120 PROCESSORS 2
    FIXTURES_REQUIRED nonlocal_one_rank)
endif()
granflow_tests_without_plots()
