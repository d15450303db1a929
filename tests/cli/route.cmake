# `meihua new` and `meihua route`: files that validate and sample, the --json shape of a
# plan, the no-route message, bad input with exit 2. Run with `cmake -P` (MODE set), this
# file is also the checker of the multi-step tests.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED EXE)
  function(run expected_rc)
    execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc STREQUAL expected_rc)
      message(FATAL_ERROR "meihua ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
    endif()
    set(out "${out}" PARENT_SCOPE)
    set(err "${err}" PARENT_SCOPE)
  endfunction()
  file(MAKE_DIRECTORY ${DIR})
  if(MODE STREQUAL "new")
    # Every layout writes a file that validates and samples; its start stands on poles.
    foreach(layout competition line:5 grid:3x4 random:30)
      string(MAKE_C_IDENTIFIER ${layout} stem)
      set(f ${DIR}/${stem}.json)
      run(0 new --layout ${layout} --write ${f})
      run(0 validate ${f})
      run(0 sample ${f} --t 0 --json)
      if(NOT out MATCHES "\"planted\": {\n *\"left\": [0-9]+,\n *\"right\": [0-9]+")
        message(FATAL_ERROR "new --layout ${layout}: the feet are not planted at t = 0:\n${out}")
      endif()
      run(0 sample ${f} --fps 10 --json)
    endforeach()
    run(0 new --layout random:12 --seed 7 --write ${DIR}/a.json)
    run(0 new --layout random:12 --seed 7 --write ${DIR}/b.json)
    run(0 new --layout random:12 --seed 8 --write ${DIR}/c.json)
    file(READ ${DIR}/a.json a)
    file(READ ${DIR}/b.json b)
    file(READ ${DIR}/c.json c)
    if(NOT a STREQUAL b OR a STREQUAL c)
      message(FATAL_ERROR "random layouts do not follow the seed")
    endif()
  elseif(MODE STREQUAL "route_write")
    # A planned route written as a performance validates, samples, and plans again the same.
    run(0 new --layout grid:4x3 --write ${DIR}/grid.json)
    run(0 route ${DIR}/grid.json --from 0,1 --to 10,11 --json --write ${DIR}/planned.json)
    set(plan "${out}")
    if(NOT plan MATCHES "^{\n  \"feasible\": true,\n  \"cost\": [0-9.e+-]+,\n  \"items\": \\[\n    {\n      \"kind\": \"(action|jump)\",\n      \"name\": \"[A-Za-z0-9]+\",\n      \"left_pole\": [0-9]+,\n      \"right_pole\": [0-9]+,\n      \"duration\": [0-9.e+-]+\n    }")
      message(FATAL_ERROR "route --json has the wrong shape:\n${plan}")
    endif()
    if(NOT plan MATCHES "\"left_pole\": 10,\n      \"right_pole\": 11,\n      \"duration\": [0-9.e+-]+\n    }\n  \\],\n  \"expanded\": [0-9]+\n}\n$")
      message(FATAL_ERROR "route --json does not end on the goal stance:\n${plan}")
    endif()
    run(0 validate ${DIR}/planned.json)
    run(0 sample ${DIR}/planned.json --fps 5 --json)
    file(READ ${DIR}/planned.json text)
    if(NOT text MATCHES "\"routine\": \\[\n    {\"kind\": ")
      message(FATAL_ERROR "the written performance has no routine")
    endif()
  endif()
  return()
endif()

set(_mh $<TARGET_FILE:meihua>)
set(_self ${CMAKE_CURRENT_LIST_FILE})
set(_check ${CMAKE_CURRENT_LIST_DIR}/scripts/check_output.cmake)
set(_out ${CMAKE_BINARY_DIR}/test-out/route)
foreach(mode new route_write)
  add_test(NAME cli.route_${mode} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} -DMODE=${mode} -DDIR=${_out}/${mode} -P ${_self})
  set_tests_properties(cli.route_${mode} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endforeach()

function(meihua_route_cli name expected_rc expected_regex)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} "-DARGS=${_args}"
           -DRC=${expected_rc} "-DREGEX=${expected_regex}" -P ${_check})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endfunction()

meihua_route_cli(new_absurd_line 2 "^meihua: new: layout line:0: a line stage needs 2 to 10000 poles\n$"
  new --layout line:0 --write ${_out}/never.json)
meihua_route_cli(new_absurd_random 2 "^meihua: new: layout random:100000000: a random stage needs 2 to 10000 poles\n$"
  new --layout random:100000000 --write ${_out}/never.json)
meihua_route_cli(new_bad_grid 2 "layout grid:3: expected grid:RxC" new --layout grid:3 --write ${_out}/never.json)
meihua_route_cli(new_unknown_layout 2 "unknown layout \\(known: competition, line:N, grid:RxC, random:N\\)"
  new --layout hexagon --write ${_out}/never.json)
meihua_route_cli(new_seed_without_random 2 "--seed only applies to --layout random:N"
  new --layout line:4 --seed 3 --write ${_out}/never.json)
meihua_route_cli(new_needs_write 2 "--write" new --layout line:4)

# The demo stage: from the start to the last pair; the text form ends with the cost line.
meihua_route_cli(route_demo_text 0 "\ncost [0-9.]+ s, [0-9]+ moves, [0-9.]+ s; [0-9]+ states expanded"
  route --from 1,0 --to 19,20)
meihua_route_cli(route_demo_json 0 "^{\n  \"feasible\": true,\n  \"cost\": [0-9.]+,\n  \"items\": \\[\n"
  route --from 1,0 --to 19,20 --json)
meihua_route_cli(route_demo_prefer_jumps 0 "jumps, [0-9]+ moves" route --from 1,0 --to 19,20 --prefer jumps)
# No route: a V0 too low to leave the ladder names the first gap and the V0 that crosses it.
meihua_route_cli(route_no_route 2
  "^meihua: route: no route to poles 19 and 20: the gap from pole [0-9]+ to pole [0-9]+ \\(distance [0-9.]+ m, rise -?[0-9.]+ m\\) cannot be crossed: a jump needs v0 [0-9.]+ m/s \\(--max-v0 1.00\\), a step a reach of [0-9.]+ m \\(the longest step here reached [0-9.]+ m\\)\n$"
  route --from 1,0 --to 19,20 --max-v0 1)
meihua_route_cli(route_unknown_pole 2 "^meihua: route: to: no pole 77 on the stage\n$" route --from 1,0 --to 77)
meihua_route_cli(route_bad_stance 2 "give LEFT,RIGHT" route --from 1,0,3 --to 19,20)
meihua_route_cli(route_bad_prefer 2 "--prefer fast: expected time, steps or jumps" route --from 1,0 --to 19,20 --prefer fast)
meihua_route_cli(route_bad_v0 2 "--max-v0 must be in" route --from 1,0 --to 19,20 --max-v0 0)
