# granflow test suite: unit tests (GoogleTest), command-line tests, verification and regression.
find_package(GTest REQUIRED)
include(GoogleTest)

# Test binaries link deal.II, PETSc and MPI and start slowly on a loaded machine: list their
# tests when ctest runs (not at build time) and give the listing time.
set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)
function(gtest_discover_tests)
  _gtest_discover_tests(${ARGN} DISCOVERY_TIMEOUT 300)
endfunction()

# Run a command, check its exit code and that its output matches a regular expression:
# granflow_add_cli_test(NAME name EXIT_CODE n MATCH regex COMMAND args...)
function(granflow_add_cli_test)
  cmake_parse_arguments(T "" "NAME;EXIT_CODE;MATCH;LABEL" "COMMAND" ${ARGN})
  add_test(NAME ${T_NAME}
    COMMAND ${CMAKE_COMMAND}
      -DEXPECTED_EXIT=${T_EXIT_CODE} -DEXPECTED_MATCH=${T_MATCH}
      "-DCOMMAND=${T_COMMAND}"
      -P ${CMAKE_SOURCE_DIR}/tests/cli/expect.cmake)
  if(T_LABEL)
    set_tests_properties(${T_NAME} PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

# Several tests of one command, one line each:
# granflow_add_cli_tests(EXIT_CODE n LABEL l COMMAND command... [AFTER args...]
#                        TESTS name "args" "regex" [name "args" "regex" ...])
# Test `name` runs `command args AFTER-args` (args split as a shell would: quote an argument
# with spaces in '...') and expects regex, as granflow_add_cli_test.
function(granflow_add_cli_tests)
  cmake_parse_arguments(T "" "EXIT_CODE;LABEL" "COMMAND;AFTER;TESTS" ${ARGN})
  list(LENGTH T_TESTS _n)
  math(EXPR _rest "${_n} % 3")
  if(_n EQUAL 0 OR NOT _rest EQUAL 0)
    message(FATAL_ERROR "granflow_add_cli_tests: TESTS takes triples name \"args\" \"regex\"")
  endif()
  while(T_TESTS)
    list(POP_FRONT T_TESTS _name _args _match)
    separate_arguments(_args UNIX_COMMAND "${_args}")
    granflow_add_cli_test(NAME ${_name} EXIT_CODE ${T_EXIT_CODE} LABEL ${T_LABEL} MATCH "${_match}"
      COMMAND ${T_COMMAND} ${_args} ${T_AFTER})
  endwhile()
endfunction()

# A GoogleTest binary and its tests, listed when ctest runs:
# granflow_add_gtest(name SOURCES files... LIBRARIES libs... [DEFINITIONS defs...] LABEL l
#                    [further arguments of gtest_discover_tests])
function(granflow_add_gtest name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBRARIES;DEFINITIONS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} ${T_LIBRARIES})
  if(T_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${T_DEFINITIONS})
  endif()
  deal_ii_setup_target(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ${T_UNPARSED_ARGUMENTS})
endfunction()

# Run a command and assert numbers from its output or its files (tests/check_numbers.py):
# granflow_add_number_test(NAME name [LABEL l] [EXIT_CODE n] CHECKS checks... [COMMAND args...])
find_program(GRANFLOW_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANFLOW_TEST_PYTHON)
  find_program(GRANFLOW_TEST_PYTHON NAMES python3 REQUIRED)
endif()
function(granflow_add_number_test)
  cmake_parse_arguments(T "" "NAME;EXIT_CODE;LABEL" "CHECKS;COMMAND" ${ARGN})
  if(NOT DEFINED T_EXIT_CODE)
    set(T_EXIT_CODE 0)
  endif()
  if(T_COMMAND)
    set(_command -- ${T_COMMAND})
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${GRANFLOW_TEST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/check_numbers.py
      --exit ${T_EXIT_CODE} ${T_CHECKS} ${_command})
  if(T_LABEL)
    set_tests_properties(${T_NAME} PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

# The CHECKS of a 2-rank run against the 1-rank run of the same file (summary.json ONE, TWO):
# 2 ranks, and torque and band to 1e-6 relative. granflow_two_rank_checks(OUT ONE TWO)
function(granflow_two_rank_checks out one two)
  set(_checks --near json:${two}:mpi_ranks 2 0)
  foreach(key torque_rotating_Nm R_c_mid_height_m W_mid_height_m R_c_surface_m W_surface_m)
    list(APPEND _checks --same json:${two}:${key} json:${one}:${key} 1e-4%)
  endforeach()
  set(${out} ${_checks} PARENT_SCOPE)
endfunction()

# Every plot costs a Python start (1-3 s): the tests of the current directory run with
# GRANFLOW_PLOTS=0 except those named (which check a PNG). Call at the end of a directory.
function(granflow_tests_without_plots)
  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(_test ${_tests})
    if(NOT _test IN_LIST ARGN)
      set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT "GRANFLOW_PLOTS=0")
    endif()
  endforeach()
endfunction()

add_subdirectory(core)
add_subdirectory(rheology)
add_subdirectory(cli)
add_subdirectory(compare)
if(GRANFLOW_WITH_SOLVER)
  add_subdirectory(solver)
  add_subdirectory(sweep)
  add_subdirectory(meshes)
  add_subdirectory(planar)
  if(TARGET granflow_migration)
    add_subdirectory(migration)
  endif()
  if(TARGET granflow_nonlocal)
    add_subdirectory(nonlocal)
    # `granflow solve` dispatches Rheology/Model = nonlocal to the fluidity solver.
    granflow_add_cli_test(NAME solve_dispatches_nonlocal EXIT_CODE 0 LABEL nonlocal
      MATCH "granflow solve: nonlocal converged"
      COMMAND ${CMAKE_BINARY_DIR}/granflow solve
              ${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm
              --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/solve_nonlocal")
  endif()
endif()
if(GRANFLOW_WITH_DEM)
  add_subdirectory(dem)
endif()
if(GRANFLOW_WITH_CALIBRATION)
  add_subdirectory(calibration)
endif()
if(GRANFLOW_WITH_DEM AND GRANFLOW_WITH_CALIBRATION)
  add_subdirectory(dem_planar)
endif()
if(GRANFLOW_WITH_SOLVER AND GRANFLOW_WITH_DEM AND GRANFLOW_WITH_CALIBRATION)
  add_subdirectory(study)
endif()
if(GRANFLOW_WITH_PTV)
  add_subdirectory(ptv)
endif()
if(GRANFLOW_WITH_SOLVER)
  add_subdirectory(golden)
  add_subdirectory(reliability)
  add_subdirectory(install)
  add_subdirectory(backend)
endif()
granflow_tests_without_plots()
