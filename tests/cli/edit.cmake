# `meihua edit`: argument errors (exit 2), no display (exit 3), a screenshot under Xvfb,
# and the window test that drives the editor with real input (tests/ui/edit_window_test.sh).
add_test(NAME cli.edit.missing_file COMMAND sh -c
  "$<TARGET_FILE:meihua> edit /nonexistent/perf.json 2>&1 | grep 'no such file' && { $<TARGET_FILE:meihua> edit /nonexistent/perf.json; test $? -eq 2; }")
set_tests_properties(cli.edit.missing_file PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
add_test(NAME cli.edit.bad_file COMMAND sh -c
  "$<TARGET_FILE:meihua> edit ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_syntax.json 2>&1 | grep -E 'bad_syntax.json:[0-9]+:[0-9]+' && { $<TARGET_FILE:meihua> edit ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_syntax.json; test $? -eq 2; }")
set_tests_properties(cli.edit.bad_file PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
add_test(NAME cli.edit.no_display COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
  sh -c "$<TARGET_FILE:meihua> edit --screenshot no.png; test $? -eq 3")
set_tests_properties(cli.edit.no_display PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
add_test(NAME cli.edit.bad_scale COMMAND sh -c "$<TARGET_FILE:meihua> edit --viewport-scale 0; test $? -eq 2")
set_tests_properties(cli.edit.bad_scale PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
add_test(NAME cli.edit.bad_ui_scale COMMAND sh -c "$<TARGET_FILE:meihua> edit --ui-scale 9 2>&1 | grep -- '--ui-scale' && { $<TARGET_FILE:meihua> edit --ui-scale 9; test $? -eq 2; }")
set_tests_properties(cli.edit.bad_ui_scale PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
find_program(MEIHUA_XVFB_RUN xvfb-run)
# Xvfb's malloc settings (the same value as MEIHUA_XVFB_TUNABLES in ./run, which explains
# them): every test that starts Xvfb uses this one.
set(MEIHUA_XVFB_TUNABLES "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=2147483647")
if(MEIHUA_XVFB_RUN)
  set(edit_shot_dir ${CMAKE_BINARY_DIR}/test-scratch/edit)
  add_test(NAME cli.edit.screenshot COMMAND ${CMAKE_COMMAND} -E env
    "GLIBC_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
    ${MEIHUA_XVFB_RUN} -a -s "-screen 0 1280x720x24"
    sh -c "mkdir -p ${edit_shot_dir} && $<TARGET_FILE:meihua> edit --screenshot ${edit_shot_dir}/shot.png --after-frames 3 && test -s ${edit_shot_dir}/shot.png")
  set_tests_properties(cli.edit.screenshot PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
  # HiDPI: at UI scale 2 (what a 192-dpi monitor gives) the timeline's rows are twice as
  # tall in window pixels (19 logical units -> 38 px) and the screenshot is written.
  add_test(NAME cli.edit.ui_scale COMMAND ${CMAKE_COMMAND} -E env
    "GLIBC_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
    ${MEIHUA_XVFB_RUN} -a -s "-screen 0 1280x720x24"
    sh -c "mkdir -p ${edit_shot_dir} && $<TARGET_FILE:meihua> edit --ui-scale 2 --print-geometry --screenshot ${edit_shot_dir}/shot2.png --after-frames 3 | grep 'row_h 38.000 ruler_y [0-9.]* ruler_h 48.000' && test -s ${edit_shot_dir}/shot2.png")
  set_tests_properties(cli.edit.ui_scale PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
  # The monitor's DPI: with Xft.dpi 192 (content scale 2) the editor opens a window twice
  # the size and draws its UI twice as large, with no option given. (-noreset keeps the
  # resource xrdb sets after xrdb disconnects.)
  find_program(MEIHUA_XRDB xrdb)
  if(MEIHUA_XRDB)
    add_test(NAME cli.edit.monitor_dpi COMMAND ${CMAKE_COMMAND} -E env
      "GLIBC_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
      ${MEIHUA_XVFB_RUN} -a -s "-screen 0 2560x1440x24 -noreset"
      sh -c "echo 'Xft.dpi: 192' | ${MEIHUA_XRDB} -nocpp -merge && mkdir -p ${edit_shot_dir} && $<TARGET_FILE:meihua> edit --print-geometry --screenshot ${edit_shot_dir}/shot_dpi.png --after-frames 3 | grep 'row_h 38.000 ruler_y [0-9.]* ruler_h 48.000' && test -s ${edit_shot_dir}/shot_dpi.png")
    set_tests_properties(cli.edit.monitor_dpi PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
  endif()
endif()
add_test(NAME cli.edit.window COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/edit_window_test.sh
  $<TARGET_FILE:meihua> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-scratch/edit-window)
set_tests_properties(cli.edit.window PROPERTIES ENVIRONMENT
  "${MEIHUA_CLI_ENV};CMAKE_COMMAND=${CMAKE_COMMAND};MEIHUA_XVFB_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
  SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
# Layout and keyboard window tests (tests/ui/edit_window_layout.sh): nothing cut off or
# covered at 1280x720 and 800x500, no overlap below; key taps, Esc and arrows with menus.
foreach(mode layout input rhythm)
  add_test(NAME cli.edit.window_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/edit_window_layout.sh
    $<TARGET_FILE:meihua> ${CMAKE_BINARY_DIR}/test-scratch/edit-window-${mode} ${mode})
  set_tests_properties(cli.edit.window_${mode} PROPERTIES ENVIRONMENT
    "${MEIHUA_CLI_ENV};MEIHUA_XVFB_TUNABLES=${MEIHUA_XVFB_TUNABLES};MEIHUA_MAKE_DRUM=$<TARGET_FILE:meihua_make_drum>"
    SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
# The rhythm controls in the window (tests/ui/rhythm_window_test.sh): a drum loaded, the
# routine fitted to it, a jump's exaggeration raised, played with the sound, saved, and
# rendered to an MP4 with the drum in it.
add_test(NAME cli.edit.rhythm_window COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/rhythm_window_test.sh
  $<TARGET_FILE:meihua> ${CMAKE_BINARY_DIR}/test-scratch/rhythm-window)
set_tests_properties(cli.edit.rhythm_window PROPERTIES ENVIRONMENT
  "${MEIHUA_CLI_ENV};MEIHUA_XVFB_TUNABLES=${MEIHUA_XVFB_TUNABLES};MEIHUA_MAKE_DRUM=$<TARGET_FILE:meihua_make_drum>"
  SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
