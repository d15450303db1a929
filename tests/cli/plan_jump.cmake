# `meihua plan` and `meihua jump`: the exact sequences of the thesis's chapter 5 (docs/references.md), JSON shapes, exit codes.
# Exact-output checks run tests/cli/scripts/check_output.cmake (cmake -P): no python needed.
set(_mh $<TARGET_FILE:meihua>)
set(_check ${CMAKE_CURRENT_LIST_DIR}/scripts/check_output.cmake)

function(meihua_plan_jump_cli name expected_rc expected_regex)
  # ARGN: the meihua arguments.
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} "-DARGS=${_args}"
           -DRC=${expected_rc} "-DREGEX=${expected_regex}" -P ${_check})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endfunction()

# Stance Action Graph: (AS4, AS4) and the standing jump, exactly (whole stdout).
meihua_plan_jump_cli(plan_as4_as4 0 "^PT1 PT2 PF2 PT3 PF1 PF3 PF1 PT1\n$" plan AS4 AS4)
meihua_plan_jump_cli(plan_jump_standing 0
  "^PT2 {PF1\\(L\\) PF1\\(R\\) PT3} {PF1\\(L\\) PF1\\(R\\) PT3} {PF1\\(L\\) PF1\\(R\\) PT3} PT3\n$"
  plan --jump standing)
meihua_plan_jump_cli(plan_as4_as4_json 0
  "^{\n  \"sequence\": \\[\n    \"PT1\",\n    \"PT2\",\n    \"PF2\",\n    \"PT3\",\n    \"PF1\",\n    \"PF3\",\n    \"PF1\",\n    \"PT1\"\n  \\]\n}\n$"
  plan AS4 AS4 --json)
meihua_plan_jump_cli(plan_jump_json 0
  "\"sequence\": \\[\n    \"PT2\",\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \\[\n      \"PF1\\(L\\)\",\n      \"PF1\\(R\\)\",\n      \"PT3\"\n    \\],\n    \"PT3\"\n  \\]"
  plan --jump standing --json)
meihua_plan_jump_cli(plan_hand 0 "^PH2 PH3 PH3 PH2\n$" plan --hand HA1 HA3)
# Bad input: exit 2 and one line saying what.
meihua_plan_jump_cli(plan_unknown_action 2 "^meihua: plan: unknown action \"AS99\" in stance_graph.json \\(known: AS1[^\n]*\\)\n$"
  plan AS4 AS99)
meihua_plan_jump_cli(plan_unknown_jump 2 "unknown jump kind \"somersault\"" plan --jump somersault)
meihua_plan_jump_cli(plan_one_action 2 "give two actions FROM TO" plan AS4)

# Jumps (docs/design.md §6): R = 2, V0 = 5, g = 9.81: low 25.85 deg, high 64.15 deg.
meihua_plan_jump_cli(jump_text 0 "low +theta +25\\.85 deg.*high +theta +64\\.15 deg" jump --distance 2 --v0 5)
meihua_plan_jump_cli(jump_json 0
  "^{\n  \"distance\": 2\\.0,\n  \"g\": 9\\.81,\n  \"high\": {\n    \"apex\": 1\\.03[0-9]*,\n    \"flight_time\": 0\\.91[0-9]*,\n    \"theta_deg\": 64\\.14[0-9]*\n  },\n  \"low\": {\n    \"apex\": 0\\.24[0-9]*,\n    \"flight_time\": 0\\.44[0-9]*,\n    \"theta_deg\": 25\\.85[0-9]*\n  },\n  \"rise\": 0\\.0,\n  \"v0\": 5\\.0\n}\n$"
  jump --distance 2 --v0 5 --json)
meihua_plan_jump_cli(jump_rise_json 0 "\"rise\": 0\\.3" jump --distance 1.5 --v0 5 --rise 0.3 --json)
# R = 3 m needs sqrt(9.81 * 3) = 5.42 m/s.
meihua_plan_jump_cli(jump_unreachable 2 "^meihua: jump: [^\n]*least v0 5\\.42 m/s[^\n]*\n$" jump --distance 3 --v0 4)
meihua_plan_jump_cli(jump_bad_v0 2 "v0" jump --distance 2 --v0 -1)
meihua_plan_jump_cli(jump_missing_distance 2 "distance" jump --v0 5)
