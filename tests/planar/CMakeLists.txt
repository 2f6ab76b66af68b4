# Planar (linear) split-bottom cell of Ch. 6: Newtonian strip verification with order, symmetry
# and widening of the granular band, migration driven by the solved planar flow, command line.
add_executable(planar_test planar_test.cc)
if(TARGET granflow_migration)
  target_link_libraries(planar_test granflow_migration granflow_solver GTest::gtest)
  target_compile_definitions(planar_test PRIVATE GRANFLOW_PLANAR_WITH_MIGRATION)
else()
  target_link_libraries(planar_test granflow_solver GTest::gtest)
endif()
target_compile_definitions(planar_test PRIVATE
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
deal_ii_setup_target(planar_test)
gtest_discover_tests(planar_test PROPERTIES LABELS planar DISCOVERY_TIMEOUT 60)

set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(O ${CMAKE_CURRENT_BINARY_DIR}/output)
# The ready planar parameter file runs through `granflow solve` (dispatch on Cell = planar).
granflow_add_cli_tests(EXIT_CODE 0 LABEL planar COMMAND ${G} solve ${P}/split_bottom_planar.prm TESTS
  planar_cli_solve "--set 'Mesh/Global refinements=0' --set 'Output/Directory=${O}/cli_solve'"
  "planar converged in [0-9]+ Newton steps")
granflow_add_cli_tests(EXIT_CODE 2 LABEL planar COMMAND ${G} solve ${P}/split_bottom_planar.prm TESTS
  planar_cli_bad_velocity "--set 'Planar cell/Wall velocity=0' --set 'Output/Directory=${O}/bad'"
  "'Planar cell/Wall velocity' = 0")
if(TARGET granflow_migration)
  # `granflow migrate` with Source = solve on the planar cell (flow solved first).
  granflow_add_number_test(NAME planar_cli_migrate_solved LABEL planar
  CHECKS --match "planar converged" --max "out:max relative change of the total liquid ([0-9.eE+-]+)" 1e-12
    COMMAND ${G} migrate ${P}/migrate_planar_solved.prm --set "Time/End time=2"
            --set "Shear band/Flow parameter file=${P}/split_bottom_planar.prm"
            --set "Output/Plot=false" --set "Output/Directory=${O}/cli_migrate_solved"
            --set "Output/Quiet=true")
  granflow_add_cli_test(NAME planar_cli_migrate_cell_mismatch EXIT_CODE 2 LABEL planar
    MATCH "'Cell/Geometry' = ring does not match"
    COMMAND ${G} migrate ${P}/migrate_ring.prm --set "Shear band/Source=solve"
            --set "Shear band/Flow parameter file=${P}/split_bottom_planar.prm"
            --set "Output/Directory=${O}/bad")
endif()
granflow_tests_without_plots()
