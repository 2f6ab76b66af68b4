add_executable(rheology_test rheology_test.cc creep_rate_law_test.cc)
target_link_libraries(rheology_test granflow_rheology GTest::gtest_main)
deal_ii_setup_target(rheology_test)
gtest_discover_tests(rheology_test PROPERTIES LABELS rheology)

# A friction law registered in the test source only, selected through the parameter file.
add_executable(friction_registry_test friction_registry_test.cc)
target_link_libraries(friction_registry_test granflow_rheology GTest::gtest_main)
deal_ii_setup_target(friction_registry_test)
gtest_discover_tests(friction_registry_test PROPERTIES LABELS rheology)
