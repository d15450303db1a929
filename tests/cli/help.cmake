# `meihua --help`: the subcommands in their documented order (by order number, then by
# name), the same in every build, whatever order the linker runs the files'
# registrations in.
add_test(NAME cli.help_order COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meihua> "-DARGS=--help" -DRC=0
  "-DREGEX=\n  demo [^\n]*\n  new [^\n]*\n  rig [^\n]*\n  ease [^\n]*\n  plan [^\n]*\n  ik [^\n]*\n  jump [^\n]*\n  route [^\n]*\n  sample [^\n]*\n  render [^\n]*\n  export [^\n]*\n  farm [^\n]*\n  validate [^\n]*\n  rhythm [^\n]*\n  beats [^\n]*\n(  edit [^\n]*\n)?  devices [^\n]*\n  bench [^\n]*\n"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/check_output.cmake)
set_tests_properties(cli.help_order PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
