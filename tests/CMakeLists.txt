# One test executable per *_tests.cc file (a test file per job), registered with ctest.
# Render and UI tests run on lavapipe with the validation layers on.
set(MEIHUA_TEST_ENV
  "XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/xdg-cache"
  "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg-runtime"
  "MEIHUA_VALIDATE=1"
  "MEIHUA_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data"
  "MEIHUA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/xdg-runtime ${CMAKE_BINARY_DIR}/xdg-cache)

function(meihua_add_tests dir libs)
  file(GLOB files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_tests.cc)
  foreach(f ${files})
    get_filename_component(stem ${f} NAME_WE)
    set(exe test_${dir}_${stem})
    add_executable(${exe} ${f})
    set_property(GLOBAL APPEND PROPERTY MEIHUA_TEST_EXECUTABLES_${dir} ${exe})
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${exe} PRIVATE ${libs} GTest::gtest GTest::gtest_main GTest::gmock meihua_warnings)
    target_compile_definitions(${exe} PRIVATE
      MEIHUA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      MEIHUA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      MEIHUA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    # ENVIRONMENT is a list; gtest_discover_tests expands its PROPERTIES unquoted three
    # times on the way to the generated test file, so each ';' needs 2^3 backslashes to
    # arrive as one element (else only XDG_CACHE_HOME was set and MEIHUA_VALIDATE=1 was
    # lost). Checked with CMake 3.25: the generated file reads ENVIRONMENT [==[a;b;c]==].
    string(REPLACE ";" "\\\\\\\\\\\\\\\\;" test_env "${MEIHUA_TEST_ENV}")
    gtest_discover_tests(${exe} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "${test_env}")
  endforeach()
endfunction()

meihua_add_tests(core meihua_core)
# The export tests read their files back with tinygltf.
foreach(t export_gltf_tests export_bvh_tests)
  if(TARGET test_core_${t})
    target_link_libraries(test_core_${t} PRIVATE meihua_export TinyGLTF::TinyGLTF)
  endif()
endforeach()
meihua_add_tests(audio meihua_audio)
if(TARGET meihua_render)
  meihua_add_tests(render meihua_render)
endif()
if(TARGET meihua_ui)
  # The editor's tests link the model only (no ImGui); the few that draw the panels or
  # bake the sprites link the ImGui side too.
  meihua_add_tests(ui meihua_editor_model)
  foreach(t first_use_tests layout_tests sprites_tests)
    target_link_libraries(test_ui_${t} PRIVATE meihua_ui)
  endforeach()
endif()

# Command-line tests: each tests/cli/*.cmake adds plain add_test() calls against
# $<TARGET_FILE:meihua>; MEIHUA_CLI_ENV is their environment.
set(MEIHUA_CLI_ENV ${MEIHUA_TEST_ENV})
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
foreach(f ${cli_tests})
  include(${f})
endforeach()

# What the sanitizer stage of `./run test` builds and runs: the meihua executable and every
# target of this folder but the audio and ui test executables (the stage runs the core,
# render and command-line tests), so a new test file or a new helper program a
# command-line test starts joins the stage without any change to the script.
add_custom_target(meihua_sanitizer_stage)
add_dependencies(meihua_sanitizer_stage meihua)
get_property(test_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(t ${test_targets})
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "EXECUTABLE" AND NOT t MATCHES "^test_(audio|ui)_")
    add_dependencies(meihua_sanitizer_stage ${t})
  endif()
endforeach()
