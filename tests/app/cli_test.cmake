# Runs the spa-validate executable CLI with ARGS (a ;-list) and fails unless it exits with
# STATUS and its output (stdout and stderr together) matches REGEX.
execute_process(COMMAND ${CLI} ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT status STREQUAL "${STATUS}")
  message(FATAL_ERROR "exit status ${status}, expected ${STATUS}; output:\n${all}")
endif()
string(REGEX MATCH "${REGEX}" found "${all}")
if(NOT found)
  message(FATAL_ERROR "output does not match '${REGEX}':\n${all}")
endif()
message(STATUS "exit status ${status}, output matches")
