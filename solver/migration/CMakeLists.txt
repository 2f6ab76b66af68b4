# granflow_migration: continuum liquid migration (thesis Ch. 6, Eq. 6.1) on the r-z or x-z cell.
# The deal.II templates live in one translation unit (migration_problem.cc); the rest is plain C++.
add_library(granflow_migration STATIC
  migration_parameters.cc
  shear_rate_profile.cc
  analytic.cc
  migration_problem.cc
  migration_run.cc)
target_include_directories(granflow_migration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_migration granflow_solver granflow_rheology granflow_core GSL::gsl
  nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_migration)
