# `meihua validate` and `meihua sample`: exit codes, located error lines, the --json shape.
# Included by tests/CMakeLists.txt to add the tests; the same file, run with `cmake -P`,
# is the checker the tests call (no python on a fresh machine).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(_mh $<TARGET_FILE:meihua>)
  set(_self ${CMAKE_CURRENT_LIST_FILE})
  set(_data ${CMAKE_CURRENT_LIST_DIR}/../data)
  function(meihua_sample_validate_cli name mode expected_rc expected_regex)
    # ARGN: the meihua arguments.
    string(REPLACE ";" "|" _args "${ARGN}")
    add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} "-DARGS=${_args}" -DMODE=${mode}
             -DRC=${expected_rc} "-DREGEX=${expected_regex}" -P ${_self})
    set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
  endfunction()

  meihua_sample_validate_cli(validate_ok output 0 "^ok\n$" validate ${_data}/perf_small.json)
  # Every error line is `file:line:col: /pointer: message`, nothing else on stdout.
  meihua_sample_validate_cli(validate_time_backwards output 2
    "^[^\n]*bad_time_backwards\\.json:9:13: /tracks/left_foot/3/t: time goes backwards \\(2\\.5 after 3\\)\n[^\n]*bad_time_backwards\\.json:10:13: /tracks/left_foot/4/t: two keys at time 2\\.5[^\n]*\n$"
    validate ${_data}/bad_time_backwards.json)
  meihua_sample_validate_cli(validate_syntax output 2 "bad_syntax\\.json:6:5: /poles: [^\n]*expected ',' or '\\]'"
    validate ${_data}/bad_syntax.json)
  meihua_sample_validate_cli(validate_missing_pole output 2
    "bad_missing_pole\\.json:7:43: /start/right_pole: no pole with id 3.*:9:52: /routine/0/left_pole: no pole with id 9.*:13:65: /tracks/left_foot/0/pole: no pole with id 42"
    validate ${_data}/bad_missing_pole.json)
  meihua_sample_validate_cli(validate_lines output 2 "^([^\n]+:[0-9]+:[0-9]+: /[^\n]*: [^\n]+\n)+$"
    validate ${_data}/bad_values.json)
  meihua_sample_validate_cli(validate_missing_file output 2 "nonexistent\\.json: cannot open: No such file or directory"
    validate ${_data}/nonexistent.json)
  meihua_sample_validate_cli(validate_no_file output 2 "file" validate)
  return()
endif()

# ---- script mode: run EXE with ARGS ('|'-separated) and check -------------------------
string(REPLACE "|" ";" _args "${ARGS}")
execute_process(COMMAND ${EXE} ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${RC}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(MODE STREQUAL "output")
  set(all "${out}${err}")
  if(NOT all MATCHES "${REGEX}")
    message(FATAL_ERROR "output does not match ${REGEX}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  return()
endif()
message(FATAL_ERROR "unknown MODE ${MODE}")
