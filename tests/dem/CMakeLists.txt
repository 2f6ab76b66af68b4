add_executable(dem_test snapshot_test.cc contact_test.cc liquid_test.cc)
target_link_libraries(dem_test granflow_dem GTest::gtest_main)
deal_ii_setup_target(dem_test)
gtest_discover_tests(dem_test PROPERTIES LABELS dem)
