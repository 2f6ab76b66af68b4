# granflow_dem: the DEM engine (plain C++17 + threads); deal.II only for parameter binding and
# for the HDF5 library it was built with (snapshots use the HDF5 C API).
granflow_add_component(NAME DEM LIBRARY granflow_dem
  SOURCES checkpoint_fields.cc engine.cc lammps_export.cc simulation.cc snapshot.cc
  LINK granflow_core Threads::Threads nlohmann_json::nlohmann_json
  COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/dem_commands.cc)

# Small tools next to the DEM benchmarks (band check, benchmark driver).
add_executable(dem_band_profile ${CMAKE_SOURCE_DIR}/benchmarks/dem/band_profile.cc)
target_link_libraries(dem_band_profile granflow_dem)
deal_ii_setup_target(dem_band_profile)
set_target_properties(dem_band_profile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_executable(dem_benchmark ${CMAKE_SOURCE_DIR}/benchmarks/dem/dem_benchmark.cc)
target_link_libraries(dem_benchmark granflow_dem)
deal_ii_setup_target(dem_benchmark)
set_target_properties(dem_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_executable(dem_scaling ${CMAKE_SOURCE_DIR}/benchmarks/dem/dem_scaling.cc)
target_link_libraries(dem_scaling granflow_dem)
deal_ii_setup_target(dem_scaling)
set_target_properties(dem_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The engine's force pass, integration and list build run every time step: optimise them fully
# (deal.II's release flags are -O2).
set_source_files_properties(engine.cc PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
