# Command-line tests of the Vulkan commands (`devices`, `render`) on lavapipe with the
# validation layers on (MEIHUA_VALIDATE=1 in MEIHUA_CLI_ENV).

# Run as `cmake -DEXE=... -DARGS=a;b -DEXPECT_CODE=n [-DEXPECT_STDERR=regex] -P render.cmake`,
# this file checks one command's exit code and its one-line error message.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED EXE AND MODE STREQUAL "camera_pan")
  set(hashes "")
  foreach(cam "30,20,8" "30,20,8,1.5,1.0,-1.0")
    string(MAKE_C_IDENTIFIER "cam_${cam}" sub)
    execute_process(COMMAND ${EXE} render --out ${DIR}/${sub} --frames 0:0 --size 160x90 --camera ${cam}
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0 OR NOT EXISTS ${DIR}/${sub}/frame_00000.png)
      message(FATAL_ERROR "render --camera ${cam} failed (${rc}): ${err}")
    endif()
    file(SHA256 ${DIR}/${sub}/frame_00000.png hash)
    list(APPEND hashes "${hash}")
  endforeach()
  list(GET hashes 0 plain)
  list(GET hashes 1 panned)
  if("${plain}" STREQUAL "${panned}")
    message(FATAL_ERROR "--camera with an orbited point rendered the same frame as without (${plain})")
  endif()
  return()
endif()
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED EXE)
  execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL EXPECT_CODE)
    message(FATAL_ERROR "expected exit code ${EXPECT_CODE}, got '${rc}'\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
    message(FATAL_ERROR "stderr does not match '${EXPECT_STDERR}': ${err}")
  endif()
  string(STRIP "${err}" err_stripped)
  if(NOT EXPECT_CODE EQUAL 0 AND err_stripped MATCHES "\n")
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
    -DEXPECT_CODE=2 "-DEXPECT_STDERR=no-such-gpu"
    -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.devices_bad_select PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endif()

if(TARGET meihua_render)
  # Smoke test: three frames headless with validation on; any validation error makes
  # the command exit 1 (render_to_directory checks the messenger's count).
  add_test(NAME cli.render_frames COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> "-DARGS=render;--out;${CMAKE_BINARY_DIR}/cli-render;--frames;0:2;--size;160x90;--skinning;dqs"
    -DEXPECT_CODE=0 -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render_frames PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")

  add_test(NAME cli.render_wrote_png COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_BINARY_DIR}/cli-render/frame_00002.png)
  set_tests_properties(cli.render_wrote_png PROPERTIES DEPENDS cli.render_frames PASS_REGULAR_EXPRESSION "PNG")

  # --camera with a pan: the orbited point moves the picture (the frame differs from the
  # same orbit around the framed stage).
  add_test(NAME cli.render_camera_pan COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> -DMODE=camera_pan -DDIR=${CMAKE_BINARY_DIR}/cli-render-pan -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render_camera_pan PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")

  foreach(bad "size;0x90" "size;12by4" "frames;5:2" "frames;0:9999999" "camera;10,95,3" "camera;30,20,8,0,1" "camera;30,20,8,0,1,0,5" "skinning;xyz")
    list(GET bad 0 opt)
    list(GET bad 1 val)
    string(MAKE_C_IDENTIFIER "${opt}_${val}" id)
    add_test(NAME cli.render_bad_${id} COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:meihua> "-DARGS=render;--out;${CMAKE_BINARY_DIR}/cli-render-bad;--${opt};${val}"
      -DEXPECT_CODE=2 -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(cli.render_bad_${id} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
  endforeach()

  add_test(NAME cli.render_missing_file COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> "-DARGS=render;${CMAKE_BINARY_DIR}/no-such-performance.json;--out;${CMAKE_BINARY_DIR}/cli-render-bad"
    -DEXPECT_CODE=2 "-DEXPECT_STDERR=no-such-performance.json" -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render_missing_file PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")

  add_test(NAME cli.render_no_driver COMMAND ${CMAKE_COMMAND}
    -DEXE=$<TARGET_FILE:meihua> "-DARGS=render;--out;${CMAKE_BINARY_DIR}/cli-render-bad;--frames;0:0"
    -DEXPECT_CODE=3 "-DEXPECT_STDERR=no Vulkan driver" -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render_no_driver PROPERTIES ENVIRONMENT
    "${MEIHUA_CLI_ENV};VK_ICD_FILENAMES=${CMAKE_BINARY_DIR}/no-such-icd.json;VK_DRIVER_FILES=${CMAKE_BINARY_DIR}/no-such-icd.json")
endif()
