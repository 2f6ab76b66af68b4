# granflow_calibration: coarse-graining of DEM snapshots (own or imported from LAMMPS/LIGGGHTS
# and MercuryDPM) and the fits of the generalized rheology. Plain C++17; deal.II only for the
# parameter binding. Depends on granflow_dem (snapshot reader) and granflow_rheology, never on
# the solver.
granflow_add_component(NAME CALIBRATION LIBRARY granflow_calibration
  SOURCES kernel.cc coarse_graining.cc importers.cc cg_run.cc least_squares.cc rheology_fits.cc
          ensemble.cc shear_bands.cc nonlocal_width_fit.cc calibration_run.cc
  LINK granflow_dem granflow_rheology granflow_compare granflow_core GSL::gsl
       nlohmann_json::nlohmann_json
  COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/calibration_commands.cc)
