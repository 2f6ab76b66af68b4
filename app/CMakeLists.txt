# The granflow executable: subcommands in thin files over the libraries. Each component lists
# its command sources in GRANFLOW_<COMPONENT>_COMMAND_SOURCES (set in its own CMakeLists.txt).
set(_sources granflow.cc parameter_options.cc rheology_command.cc compare_command.cc)
set(_libraries granflow_compare granflow_rheology granflow_core)
set(_definitions "")
foreach(_component SOLVER DEM CALIBRATION PTV)
  if(GRANFLOW_WITH_${_component})
    list(APPEND _sources ${GRANFLOW_${_component}_COMMAND_SOURCES})
    list(APPEND _libraries ${GRANFLOW_${_component}_LIBRARIES})
    list(APPEND _definitions GRANFLOW_WITH_${_component})
  endif()
endforeach()
add_executable(granflow ${_sources})
target_include_directories(granflow PRIVATE ${CLI11_INCLUDE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow ${_libraries})
target_compile_definitions(granflow PRIVATE ${_definitions}
  GRANFLOW_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
set_target_properties(granflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
deal_ii_setup_target(granflow)
