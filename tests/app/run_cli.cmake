# Runs one command line and checks what a script relying on it would check:
# the exit code, the last line of stdout, and (optionally) a message on
# stderr. Used as
#   cmake -DEXPECT_EXIT=N [-DEXPECT_LAST_LINE=regex] [-DEXPECT_STDERR=regex]
#         [-DEXPECT_FILE=path -DEXPECT_FILE_CONTENT=path]
#         -P run_cli.cmake -- PROGRAM ARGS...
# Everything after "--" is the command, passed through unparsed.
set(command)
set(after_separator FALSE)
math(EXPR last_arg "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last_arg})
  if(after_separator)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif("${CMAKE_ARGV${i}}" STREQUAL "--")
    set(after_separator TRUE)
  endif()
endforeach()
if(NOT command)
  message(FATAL_ERROR "run_cli.cmake: no command after --")
endif()

execute_process(COMMAND ${command} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "command: ${command}\nexit code: ${exit_code}\n--- stdout\n${out}--- stderr\n${err}")

if(NOT "${exit_code}" STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "expected exit code ${EXPECT_EXIT}\n${report}")
endif()
if(DEFINED EXPECT_LAST_LINE)
  string(STRIP "${out}" stripped)
  string(REGEX MATCH "[^\n]*$" last_line "${stripped}")
  if(NOT last_line MATCHES "${EXPECT_LAST_LINE}")
    message(FATAL_ERROR "last line '${last_line}' does not match '${EXPECT_LAST_LINE}'\n${report}")
  endif()
endif()
if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "stderr does not match '${EXPECT_STDERR}'\n${report}")
endif()
if(DEFINED EXPECT_FILE)
  file(READ "${EXPECT_FILE}" actual)
  file(READ "${EXPECT_FILE_CONTENT}" expected)
  if(NOT actual STREQUAL expected)
    message(FATAL_ERROR "${EXPECT_FILE} differs from ${EXPECT_FILE_CONTENT}:\n${actual}\n${report}")
  endif()
endif()
message(STATUS "${report}")
