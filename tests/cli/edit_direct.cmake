# Directing a routine in the editor window from an empty stage to a saved file
# (tests/ui/direct_window_test.sh: Xvfb + xdotool).
add_test(NAME cli.edit.direct_window COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/direct_window_test.sh
  $<TARGET_FILE:meihua> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-scratch/direct-window)
set_tests_properties(cli.edit.direct_window PROPERTIES ENVIRONMENT
  "${MEIHUA_CLI_ENV};CMAKE_COMMAND=${CMAKE_COMMAND};MEIHUA_XVFB_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
  SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
