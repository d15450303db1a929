# cmake -P helper for tests/cli/*.cmake (kept in scripts/ so it is not include()d): runs EXE with ARGS ('|'-separated), checks the
# exit code is RC and that stdout followed by stderr matches the regular expression REGEX.
string(REPLACE "|" ";" _args "${ARGS}")
execute_process(COMMAND ${EXE} ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${RC}\nstdout:\n${out}\nstderr:\n${err}")
endif()
set(all "${out}${err}")
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match ${REGEX}\nstdout:\n${out}\nstderr:\n${err}")
endif()
