# `cmake --install` into a temporary prefix: the installed granflow prints its version, solves a
# coarse cell from the installed parameter file and calls the installed plotting script.
add_test(NAME install_prefix_version_and_solve
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install_prefix_version_and_solve PROPERTIES LABELS install TIMEOUT 300)
