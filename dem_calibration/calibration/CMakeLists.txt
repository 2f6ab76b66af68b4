# granflow_calibration: coarse-graining of DEM snapshots (own or imported from LAMMPS/LIGGGHTS
# and MercuryDPM) and the fits of the generalized rheology. Plain C++17; deal.II only for the
# parameter binding. Depends on granflow_dem (snapshot reader) and granflow_rheology, never on
# the solver.
add_library(granflow_calibration STATIC
  kernel.cc
  coarse_graining.cc
  importers.cc
  cg_run.cc
  least_squares.cc
  rheology_fits.cc
  ensemble.cc
  shear_bands.cc
  nonlocal_width_fit.cc
  calibration_run.cc)
target_include_directories(granflow_calibration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_calibration granflow_dem granflow_rheology granflow_compare granflow_core GSL::gsl
  nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_calibration)

set(GRANFLOW_CALIBRATION_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/calibration_commands.cc
  PARENT_SCOPE)
set(GRANFLOW_CALIBRATION_LIBRARIES granflow_calibration PARENT_SCOPE)
