# SIGKILL during the editor's save and autosave (ui::save, ui::autosave_tick) at random
# moments, 200 times, on a large performance: FILE is always the old or the new complete
# file, FILE.autosave absent or complete, and the next save leaves no temporary
# (tests/cli/hostile_editor_save.cpp). Only where the editor is built.
if(TARGET meihua_ui)
  add_executable(hostile_editor_save ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_editor_save.cpp)
  target_link_libraries(hostile_editor_save PRIVATE meihua_ui meihua_warnings)
  set(_hostile_editor_dir ${CMAKE_BINARY_DIR}/test-scratch/hostile/editor_kill)
  add_test(NAME cli.hostile.editor_kill_during_save COMMAND bash -c "
    set -e; d='${_hostile_editor_dir}'; rm -rf \"$d\"; mkdir -p \"$d\"
    $<TARGET_FILE:meihua> demo --write \"$d/source.json\" --min-keys 4000 >/dev/null
    $<TARGET_FILE:hostile_editor_save> \"$d/source.json\" \"$d/kill\" 200")
  set_tests_properties(cli.hostile.editor_kill_during_save PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 600)
endif()
