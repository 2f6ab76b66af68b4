# granflow_solver: the deal.II continuum solver. cell/: the cells (ring, planar) behind the Cell
# interface; model/: the flow models (swirl, full, nonlocal) behind FlowModel, registered by
# name; run.cc: the one run driver of every cell x model. The discretizations are
# swirl_solver.cc, full_solver.cc and nonlocal/.
option(GRANFLOW_USE_PETSC "Use PETSc instead of Trilinos for the solver's linear algebra" OFF)

add_library(granflow_solver STATIC
  solver_parameters.cc
  adaptive_refinement.cc
  split_bottom_mesh.cc
  distributed_mesh.cc
  mesh_file.cc
  discretization.cc
  swirl_solver.cc
  full_solver.cc
  shear_band.cc
  run_output.cc
  planar_cell.cc
  cell/cell.cc
  cell/ring.cc
  cell/planar.cc
  model/registry.cc
  model/swirl.cc
  model/full.cc
  model/nonlocal.cc
  nonlocal/nonlocal_parameters.cc
  nonlocal/fluidity_model.cc
  nonlocal/nonlocal_solver.cc
  nonlocal/nonlocal_run.cc
  run.cc)
target_include_directories(granflow_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_solver granflow_rheology granflow_core GSL::gsl
  nlohmann_json::nlohmann_json)
if(GRANFLOW_USE_PETSC)
  target_compile_definitions(granflow_solver PUBLIC GRANFLOW_USE_PETSC)
endif()
deal_ii_setup_target(granflow_solver)

set(GRANFLOW_SOLVER_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/solver_commands.cc PARENT_SCOPE)
set(GRANFLOW_SOLVER_LIBRARIES granflow_solver PARENT_SCOPE)
