# Runs COMMAND (a ;-list), checks the exit code is EXPECTED_EXIT and stdout+stderr match
# EXPECTED_MATCH (a CMake regular expression).
execute_process(COMMAND ${COMMAND}
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT "${code}" STREQUAL "${EXPECTED_EXIT}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECTED_EXIT}\n--- output ---\n${all}")
endif()
if(NOT "${all}" MATCHES "${EXPECTED_MATCH}")
  message(FATAL_ERROR "output does not match '${EXPECTED_MATCH}'\n--- output ---\n${all}")
endif()
message(STATUS "ok: exit ${code}, output matches")
