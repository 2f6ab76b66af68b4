# granflow_core: input handling, run directories, atomic files, tables, the erf band-profile fit
# shared by the continuum solver and the DEM calibration. Knows no physics beyond that.
add_library(granflow_core STATIC
  atomic_file.cc
  child_process.cc
  parameter_input.cc
  run_directory.cc
  csv_table.cc
  erf_profile_fit.cc)
target_include_directories(granflow_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_core nlohmann_json::nlohmann_json GSL::gsl)
deal_ii_setup_target(granflow_core)
