# run_step(name command args...): run a command in ${WORK}, stop the test with its output if it
# fails, report the time it took; its standard output is left in step_output.
function(run_step name)
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK}
    RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t0}")
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${name} failed (exit ${code})\n${out}\n${err}")
  endif()
  message(STATUS "${name}: ok in ${dt} s")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
