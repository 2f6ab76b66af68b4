# Planar (linear) split-bottom DEM cell with liquid migration, planar coarse-graining and the
# D_liq fit of Sec. 6.3.1.
add_executable(dem_planar_test planar_cell_test.cc liquid_front_options_test.cc)
target_link_libraries(dem_planar_test granflow_calibration granflow_dem GTest::gtest_main)
deal_ii_setup_target(dem_planar_test)
gtest_discover_tests(dem_planar_test PROPERTIES LABELS "dem;migration")

# Eq. 6.2 of the coarse-grained DEM profiles is the continuum definition of granflow migrate.
if(TARGET granflow_migration)
  add_executable(dem_planar_front_test front_definition_test.cc)
  target_link_libraries(dem_planar_front_test granflow_calibration granflow_migration
    GTest::gtest_main)
  deal_ii_setup_target(dem_planar_front_test)
  gtest_discover_tests(dem_planar_front_test PROPERTIES LABELS "migration")

  # The fit recovers a known D_liq from synthetic fronts of the continuum model (~20 s).
  add_test(NAME dliq_fit_recovers_synthetic
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_synthetic_test.sh ${CMAKE_BINARY_DIR}/granflow
      ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fit_synthetic_work)
  set_tests_properties(dliq_fit_recovers_synthetic PROPERTIES LABELS migration TIMEOUT 300)
endif()
