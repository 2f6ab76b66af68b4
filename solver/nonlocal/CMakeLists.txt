# granflow_nonlocal: nonlocal granular fluidity (Rheology/Model = nonlocal) on the solver's
# split-bottom mesh. The deal.II templates live in two translation units (solver, run driver).
add_library(granflow_nonlocal STATIC
  nonlocal_parameters.cc
  fluidity_model.cc
  nonlocal_solver.cc
  nonlocal_run.cc)
target_include_directories(granflow_nonlocal PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_nonlocal granflow_solver granflow_rheology granflow_core
  nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_nonlocal)
