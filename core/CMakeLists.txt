# granflow_core: input handling, run directories, atomic files. Knows no physics.
add_library(granflow_core STATIC
  atomic_file.cc
  parameter_input.cc
  run_directory.cc
  csv_table.cc)
target_include_directories(granflow_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_core nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_core)
