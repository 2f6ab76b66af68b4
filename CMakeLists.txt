# granflow: continuum and DEM prediction of dry and wet granular flow in split-bottom cells.
cmake_minimum_required(VERSION 3.13.4)

# Release unless told otherwise (deal.II would pick Debug for a DebugRelease installation).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Build type (Release or Debug)" FORCE)
endif()

find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT ${deal.II_FOUND})
  message(FATAL_ERROR
    "granflow needs deal.II >= 9.4 (with PETSc, Trilinos, METIS, MPI, HDF5, p4est).\n"
    "On Debian 12 run: bash scripts/install_dependencies.sh")
endif()

# Name every missing feature at once, not one per configure attempt.
set(_granflow_missing "")
foreach(_feature PETSC TRILINOS METIS MPI HDF5 P4EST GSL)
  if(NOT DEAL_II_WITH_${_feature})
    list(APPEND _granflow_missing ${_feature})
  endif()
endforeach()
if(_granflow_missing)
  message(FATAL_ERROR
    "deal.II at ${DEAL_II_PATH} lacks features granflow needs: ${_granflow_missing}.\n"
    "Configure deal.II with DEAL_II_WITH_<FEATURE>=ON for each, or install Debian's libdeal.ii-dev.")
endif()

deal_ii_initialize_cached_variables()
project(granflow VERSION 0.1.0 LANGUAGES CXX C)

include(GNUInstallDirs)

# The git commit of the sources, fixed at configure time (`granflow --version`, every
# summary.json). CMake re-configures when the checkout moves to another commit. Outside a git
# checkout (a release tarball) give it with -DGRANFLOW_GIT_HASH=...; the fallback is `unknown`.
set(GRANFLOW_GIT_HASH "" CACHE STRING "git commit of the sources (empty: ask git at configure)")
set(_granflow_git_hash "${GRANFLOW_GIT_HASH}")
if(NOT _granflow_git_hash)
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _granflow_git_hash
      RESULT_VARIABLE _granflow_git_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _granflow_git_dir
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT _granflow_git_result EQUAL 0)
      set(_granflow_git_hash "")
    elseif(EXISTS "${_granflow_git_dir}/logs/HEAD")
      # every commit and checkout appends to it: re-run the configure step then
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_granflow_git_dir}/logs/HEAD")
    endif()
  endif()
endif()
if(NOT _granflow_git_hash)
  set(_granflow_git_hash "unknown")
endif()
set(GRANFLOW_GIT_HASH_IN_USE "${_granflow_git_hash}")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

# Reliability checks (scripts/run_sanitizers.sh): build granflow's own targets with sanitizers,
# e.g. -DGRANFLOW_SANITIZERS="address;undefined". Empty (the default): none.
set(GRANFLOW_SANITIZERS "" CACHE STRING "Sanitizers for granflow targets, e.g. address;undefined")
if(GRANFLOW_SANITIZERS)
  list(JOIN GRANFLOW_SANITIZERS "," _granflow_sanitize)
  add_compile_options(-fsanitize=${_granflow_sanitize} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_granflow_sanitize})
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(GSL REQUIRED)
find_package(Threads REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# Components; each can be switched off (e.g. to build the others while one is being changed).
function(granflow_component_option _name _folder _help)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${_folder}/CMakeLists.txt)
    option(${_name} "${_help}" ON)
  else()
    option(${_name} "${_help}" OFF)
  endif()
endfunction()
granflow_component_option(GRANFLOW_WITH_SOLVER solver "Build the continuum solver (solver/)")
granflow_component_option(GRANFLOW_WITH_DEM dem_calibration/dem "Build the DEM engine")
granflow_component_option(GRANFLOW_WITH_CALIBRATION dem_calibration/calibration
  "Build coarse-graining and calibration")
granflow_component_option(GRANFLOW_WITH_PTV dem_calibration/ptv
  "Build the particle-tracking (PTV) surface-band tool")
option(GRANFLOW_BUILD_TESTS "Build the test suite" ON)

# A component's static library and what the granflow executable takes from it (app/):
# granflow_add_component(NAME COMPONENT LIBRARY target SOURCES files... LINK libraries...
#                        COMMAND_SOURCES files...) sets GRANFLOW_<COMPONENT>_COMMAND_SOURCES and
# GRANFLOW_<COMPONENT>_LIBRARIES in the scope above the component's folder (a macro for that).
macro(granflow_add_component)
  cmake_parse_arguments(_component "" "NAME;LIBRARY" "SOURCES;LINK;COMMAND_SOURCES" ${ARGN})
  add_library(${_component_LIBRARY} STATIC ${_component_SOURCES})
  target_include_directories(${_component_LIBRARY} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${_component_LIBRARY} ${_component_LINK})
  deal_ii_setup_target(${_component_LIBRARY})
  set(GRANFLOW_${_component_NAME}_COMMAND_SOURCES ${_component_COMMAND_SOURCES} PARENT_SCOPE)
  set(GRANFLOW_${_component_NAME}_LIBRARIES ${_component_LIBRARY} PARENT_SCOPE)
endmacro()

add_subdirectory(core)
add_subdirectory(rheology)
add_subdirectory(dem_calibration/compare)
if(GRANFLOW_WITH_SOLVER)
  add_subdirectory(solver)
  # Continuum liquid migration (Ch. 6) builds on the solver's mesh and flow fields. It uses no
  # solver linear algebra: the PETSc build (scripts/run_petsc_tests.sh) leaves it out.
  option(GRANFLOW_WITH_MIGRATION "Build continuum liquid migration (solver/migration)" ON)
  if(GRANFLOW_WITH_MIGRATION AND EXISTS ${CMAKE_SOURCE_DIR}/solver/migration/CMakeLists.txt)
    add_subdirectory(solver/migration)
  endif()
  # Nonlocal granular fluidity (Rheology/Model = nonlocal) on the solver's mesh.
  if(EXISTS ${CMAKE_SOURCE_DIR}/solver/nonlocal/CMakeLists.txt)
    add_subdirectory(solver/nonlocal)
  endif()
endif()
if(GRANFLOW_WITH_DEM)
  add_subdirectory(dem_calibration/dem)
endif()
if(GRANFLOW_WITH_CALIBRATION)
  add_subdirectory(dem_calibration/calibration)
endif()
if(GRANFLOW_WITH_PTV)
  add_subdirectory(dem_calibration/ptv)
endif()
add_subdirectory(app)

# `cmake --install build [--prefix DIR]`: bin/granflow, and in share/granflow/ the Python
# scripts it calls (plots, granflow_io.py) and the parameter files. The installed granflow
# finds its scripts relative to itself (core/build_info.cc).
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/granflow/scripts
  USE_SOURCE_PERMISSIONS FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY parameter_files/ DESTINATION ${CMAKE_INSTALL_DATADIR}/granflow/parameter_files)

if(GRANFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
