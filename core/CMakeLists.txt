# granflow_core: input handling, run directories, atomic files, tables, the erf band-profile fit
# and the liquid-front definition (Eq. 6.2)
# shared by the continuum solver and the DEM calibration. Knows no physics beyond that.
add_library(granflow_core STATIC
  atomic_file.cc
  child_process.cc
  parameter_input.cc
  parameter_helpers.cc
  input_paths.cc
  run_directory.cc
  csv_table.cc
  erf_profile_fit.cc
  liquid_front.cc
  build_info.cc
  progress.cc)
target_include_directories(granflow_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_core nlohmann_json::nlohmann_json GSL::gsl)
deal_ii_setup_target(granflow_core)

# Version, git hash and script locations for build_info.cc only (a header in the build tree,
# rewritten only when a value changes, so a new commit recompiles one file).
file(RELATIVE_PATH GRANFLOW_SCRIPTS_FROM_BIN ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/granflow/scripts)
configure_file(build_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/granflow_build_config.h
  @ONLY)
set_source_files_properties(build_info.cc PROPERTIES
  INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated)
