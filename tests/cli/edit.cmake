# `meihua edit`: argument errors (exit 2), no display (exit 3), a screenshot under Xvfb,
# and the window test that drives the editor with real input (tests/ui/edit_window_test.sh).
add_test(NAME cli.edit.missing_file COMMAND sh -c
  "$<TARGET_FILE:meihua> edit /nonexistent/perf.json 2>&1 | grep 'no such file' && { $<TARGET_FILE:meihua> edit /nonexistent/perf.json; test $? -eq 2; }")
set_tests_properties(cli.edit.missing_file PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
add_test(NAME cli.edit.bad_file COMMAND sh -c
  "$<TARGET_FILE:meihua> edit ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_syntax.json 2>&1 | grep -E 'bad_syntax.json:[0-9]+:[0-9]+' && { $<TARGET_FILE:meihua> edit ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_syntax.json; test $? -eq 2; }")
set_tests_properties(cli.edit.bad_file PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
