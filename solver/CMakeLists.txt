# granflow_solver: the deal.II continuum solver for the split-bottom cell. The heavy deal.II
# templates live in few translation units (the swirl solver, the run driver).
option(GRANFLOW_USE_PETSC "Use PETSc instead of Trilinos for the solver's linear algebra" OFF)

add_library(granflow_solver STATIC
  solver_parameters.cc
  split_bottom_mesh.cc
  swirl_solver.cc
  full_solver.cc
  shear_band.cc
  run_output.cc
  split_bottom_run.cc
  planar_cell.cc
  planar_run.cc)
target_include_directories(granflow_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_solver granflow_rheology granflow_core GSL::gsl
  nlohmann_json::nlohmann_json)
if(GRANFLOW_USE_PETSC)
  target_compile_definitions(granflow_solver PUBLIC GRANFLOW_USE_PETSC)
endif()
deal_ii_setup_target(granflow_solver)

set(GRANFLOW_SOLVER_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/solver_commands.cc PARENT_SCOPE)
set(GRANFLOW_SOLVER_LIBRARIES granflow_solver PARENT_SCOPE)
