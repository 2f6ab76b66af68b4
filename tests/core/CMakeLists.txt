add_executable(core_test core_test.cc)
target_link_libraries(core_test granflow_core GTest::gtest_main)
deal_ii_setup_target(core_test)
gtest_discover_tests(core_test PROPERTIES LABELS core)
