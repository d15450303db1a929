# `meihua plan` and `meihua jump`: the seed's exact sequences, JSON shapes, exit codes.
# Exact-output checks run tests/cli/scripts/check_output.cmake (cmake -P): no python needed.
set(_mh $<TARGET_FILE:meihua>)
set(_check ${CMAKE_CURRENT_LIST_DIR}/scripts/check_output.cmake)

function(meihua_cli_exact name expected_rc expected_regex)
  # ARGN: the meihua arguments.
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} "-DARGS=${_args}"
           -DRC=${expected_rc} "-DREGEX=${expected_regex}" -P ${_check})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endfunction()

# Stance Action Graph: (AS4, AS4) and the standing jump, exactly (whole stdout).
meihua_cli_exact(plan_as4_as4 0 "^PT1 PT2 PF2 PT3 PF1 PF3 PF1 PT1\n$" plan AS4 AS4)
meihua_cli_exact(plan_jump_standing 0
  "^PT2 {PF1\\(L\\) PF1\\(R\\) PT3} {PF1\\(L\\) PF1\\(R\\) PT3} {PF1\\(L\\) PF1\\(R\\) PT3} PT3\n$"
  plan --jump standing)
meihua_cli_exact(plan_as4_as4_json 0
  "^{\n  \"sequence\": \\[\n    \"PT1\",\n    \"PT2\",\n    \"PF2\",\n    \"PT3\",\n    \"PF1\",\n    \"PF3\",\n    \"PF1\",\n    \"PT1\"\n  \\]\n}\n$"
  plan AS4 AS4 --json)
meihua_cli_exact(plan_jump_json 0
  "\"sequence\": \\[\n    \"PT2\",\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \"PT3\"\n  \\]"
  plan --jump standing --json)
meihua_cli_exact(plan_hand 0 "^PH2 PH3 PH3 PH2\n$" plan --hand HA1 HA3)
# Bad input: exit 2 and one line saying what.
meihua_cli_exact(plan_unknown_action 2 "^meihua: plan: unknown action \"AS99\" in stance_graph.json \\(known: AS1[^\n]*\\)\n$"
  plan AS4 AS99)
meihua_cli_exact(plan_unknown_jump 2 "unknown jump kind \"somersault\"" plan --jump somersault)
meihua_cli_exact(plan_one_action 2 "give two actions FROM TO" plan AS4)

