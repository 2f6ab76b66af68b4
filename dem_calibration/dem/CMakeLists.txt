# granflow_dem: the DEM engine (plain C++17 + threads); deal.II only for parameter binding and
# for the HDF5 library it was built with (snapshots use the HDF5 C API).
add_library(granflow_dem STATIC
  engine.cc
  simulation.cc
  snapshot.cc)
target_include_directories(granflow_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_dem granflow_core Threads::Threads nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_dem)

set(GRANFLOW_DEM_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/dem_commands.cc PARENT_SCOPE)
set(GRANFLOW_DEM_LIBRARIES granflow_dem PARENT_SCOPE)
