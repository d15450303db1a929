# Command-line tests of the Vulkan commands (`devices`, `render`) on lavapipe with the
# validation layers on (MEIHUA_VALIDATE=1 in MEIHUA_CLI_ENV).

# Run as `cmake -DEXE=... -DARGS=a;b -DEXPECT_CODE=n [-DEXPECT_STDERR=regex] -P render.cmake`,
# this file checks one command's exit code and its one-line error message.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED EXE)
  execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL EXPECT_CODE)
    message(FATAL_ERROR "expected exit code ${EXPECT_CODE}, got '${rc}'\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
    message(FATAL_ERROR "stderr does not match '${EXPECT_STDERR}': ${err}")
  endif()
  string(STRIP "${err}" err_stripped)
  if(err_stripped MATCHES "\n")
    message(FATAL_ERROR "expected a one-line error, got: ${err}")
  endif()
  return()
endif()

if(TARGET meihua_render)
  add_test(NAME cli.devices COMMAND $<TARGET_FILE:meihua> devices)
  set_tests_properties(cli.devices PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}"
    PASS_REGULAR_EXPRESSION "\\* 0: ")

  add_test(NAME cli.devices_json COMMAND $<TARGET_FILE:meihua> devices --json)
  set_tests_properties(cli.devices_json PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}"
    PASS_REGULAR_EXPRESSION "\"default\": true")

  # No driver: the loader finds no ICD; the command must exit 3 with one line, not crash.
  add_test(NAME cli.devices_no_driver COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> "-DARGS=devices" -DEXPECT_CODE=3 "-DEXPECT_STDERR=no Vulkan driver"
    -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.devices_no_driver PROPERTIES ENVIRONMENT
    "${MEIHUA_CLI_ENV};VK_ICD_FILENAMES=${CMAKE_BINARY_DIR}/no-such-icd.json;VK_DRIVER_FILES=${CMAKE_BINARY_DIR}/no-such-icd.json")

  add_test(NAME cli.devices_bad_select COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> "-DARGS=render;--out;${CMAKE_BINARY_DIR}/cli-render-bad;--frames;0:0;--device;no-such-gpu"
    -DEXPECT_CODE=3 "-DEXPECT_STDERR=no-such-gpu"
    -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.devices_bad_select PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endif()
