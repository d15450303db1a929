cmake_minimum_required(VERSION 3.25)
project(meihua VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MEIHUA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MEIHUA_WITH_RENDER "Build the Vulkan renderer" ON)
option(MEIHUA_WITH_UI "Build the ImGui editor (needs the renderer)" ON)

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Tests and the Google Benchmark binaries are on by default; a plain build of the program
# (-DMEIHUA_BUILD_TESTS=OFF -DMEIHUA_BUILD_BENCHMARKS=OFF) needs neither GoogleTest nor
# Google Benchmark.
option(MEIHUA_BUILD_TESTS "Build the tests (needs GoogleTest)" ON)
option(MEIHUA_BUILD_BENCHMARKS "Build the Google Benchmark binaries in bench/" ON)
if(MEIHUA_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(MEIHUA_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()
find_package(fmt CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)

# Our own code: warnings on and fatal. Third-party headers come in as SYSTEM.
add_library(meihua_warnings INTERFACE)
target_compile_options(meihua_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wnull-dereference -Werror)
target_compile_definitions(meihua_warnings INTERFACE GLM_FORCE_XYZW_ONLY
  GLM_ENABLE_EXPERIMENTAL GLM_FORCE_DEPTH_ZERO_TO_ONE)
if(MEIHUA_SANITIZE)
  # Any report stops the program (and fails its test): no UBSan report is only printed.
  # -O1 (last, so it wins over core's -O3): the usual level for ASan, and a quicker build.
  target_compile_options(meihua_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -O1)
  target_link_options(meihua_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# libFuzzer harnesses (tests/fuzz): clang only; core is instrumented for coverage too.
option(MEIHUA_FUZZ "Build the libFuzzer harnesses tests/fuzz/fuzz_*.cc (needs clang)" OFF)
if(MEIHUA_FUZZ)
  target_compile_options(meihua_warnings INTERFACE -fsanitize=fuzzer-no-link -Wno-error)
endif()

# ---- core: C++20 + GLM only (no Vulkan, no ImGui, no GLFW) -------------------
file(GLOB_RECURSE MEIHUA_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(meihua_core STATIC ${MEIHUA_CORE_SOURCES})
target_include_directories(meihua_core PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(meihua_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE fmt::fmt meihua_warnings)
target_compile_definitions(meihua_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL
  GLM_FORCE_DEPTH_ZERO_TO_ONE
  MEIHUA_VERSION="${PROJECT_VERSION}")
# The core's hot loops (easing, IK, FK, skinning) are written to vectorise.
target_compile_options(meihua_core PRIVATE -O3)

# Shipped data files (graphs) are embedded so the binary runs from anywhere.
file(GLOB MEIHUA_DATA_FILES CONFIGURE_DEPENDS data/*.json)
set(MEIHUA_EMBED_CPP ${CMAKE_BINARY_DIR}/generated/embedded_data.cpp)
add_custom_command(OUTPUT ${MEIHUA_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${MEIHUA_EMBED_CPP} "-DFILES=${MEIHUA_DATA_FILES}"
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${MEIHUA_DATA_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding data/*.json" VERBATIM)
target_sources(meihua_core PRIVATE ${MEIHUA_EMBED_CPP})

# ---- export: glTF 2.0 (the container through tinygltf) and BVH, on the core ------
find_package(TinyGLTF CONFIG REQUIRED)
file(GLOB MEIHUA_EXPORT_SOURCES CONFIGURE_DEPENDS src/export/*.cpp)
add_library(meihua_export STATIC ${MEIHUA_EXPORT_SOURCES})
target_link_libraries(meihua_export PUBLIC meihua_core PRIVATE TinyGLTF::TinyGLTF meihua_warnings)
# ---- audio: decoding (libsndfile), beat tracking (aubio), playback (SDL2) ------
# Linked by the app and the audio tests; the core never depends on it.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(AUBIO REQUIRED IMPORTED_TARGET aubio)
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)  # only to quiet its stderr chatter (playback.cpp)
file(GLOB MEIHUA_AUDIO_SOURCES CONFIGURE_DEPENDS src/audio/*.cpp)
add_library(meihua_audio STATIC ${MEIHUA_AUDIO_SOURCES})
target_include_directories(meihua_audio PUBLIC src)
target_link_libraries(meihua_audio PUBLIC meihua_core
  PRIVATE PkgConfig::SNDFILE PkgConfig::AUBIO PkgConfig::SDL2 PkgConfig::ALSA Threads::Threads meihua_warnings)

# ---- render: Vulkan backend + GLSL compiled to SPIR-V at build time ----------
if(MEIHUA_WITH_RENDER)
  find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
  file(GLOB MEIHUA_SHADERS CONFIGURE_DEPENDS shaders/*.comp shaders/*.vert shaders/*.frag)
  file(GLOB MEIHUA_SHADER_HEADERS CONFIGURE_DEPENDS shaders/*.h shaders/*.glsl)
  set(MEIHUA_SPIRV_HEADERS)
  foreach(src ${MEIHUA_SHADERS})
    get_filename_component(name ${src} NAME)
    string(REPLACE "." "_" var ${name})
    set(out ${CMAKE_BINARY_DIR}/generated/shaders/${name}.h)
    # --vn writes a C array, so SPIR-V is embedded in the binary and never committed.
    add_custom_command(OUTPUT ${out}
      COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2 -I${CMAKE_SOURCE_DIR}/shaders
              --vn spv_${var} -o ${out} ${src}
      DEPENDS ${src} ${MEIHUA_SHADER_HEADERS}
      COMMENT "glslang ${name}")
    list(APPEND MEIHUA_SPIRV_HEADERS ${out})
  endforeach()
  add_custom_target(meihua_shaders DEPENDS ${MEIHUA_SPIRV_HEADERS})

  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  file(GLOB MEIHUA_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
  if(NOT MEIHUA_RENDER_SOURCES)
    set(MEIHUA_WITH_RENDER OFF)
  endif()
endif()
if(MEIHUA_WITH_RENDER)
  add_library(meihua_render STATIC ${MEIHUA_RENDER_SOURCES})
  add_dependencies(meihua_render meihua_shaders)
  target_include_directories(meihua_render PUBLIC src shaders ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(meihua_render PUBLIC meihua_core Vulkan::Vulkan PkgConfig::STB
    PRIVATE meihua_warnings)
endif()

# ---- ui: the editor -----------------------------------------------------------
# Two targets. meihua_editor_model: the editor's document, history, selection and the
# commands that change them, the directing and rhythm state, the scene each frame shows;
# no ImGui (it does not link it, so a panel's code cannot creep in). meihua_ui: the ImGui
# panels, the window (GLFW, swapchain, ImGui's backends) and the main loop, over the model.
set(MEIHUA_EDITOR_MODEL_SOURCES
  ui/commands.cpp ui/curve_view.cpp ui/direct_state.cpp ui/editor_audio.cpp ui/editor_model.cpp
  ui/export_menu.cpp ui/history.cpp ui/key_taps.cpp ui/onion.cpp ui/rhythm.cpp ui/routine_commands.cpp
  ui/scene_frame.cpp ui/stage_pick.cpp ui/timeline_view.cpp)
set(MEIHUA_UI_SOURCES
  ui/editor_app.cpp ui/editor_bench.cpp ui/editor_frame.cpp ui/editor_screenshot.cpp ui/editor_test_hooks.cpp
  ui/editor_window.cpp ui/imgui_backends.cpp ui/swapchain.cpp ui/sprites.cpp
  ui/panels_curves.cpp ui/panels_file.cpp ui/panels_jump.cpp ui/panels_keys_overlay.cpp ui/panels_layout.cpp
  ui/panels_menu_bar.cpp ui/panels_modals.cpp ui/panels_rhythm.cpp ui/panels_routine.cpp ui/panels_stage.cpp
  ui/panels_status_bar.cpp ui/panels_timeline.cpp ui/panels_viewport.cpp ui/shortcuts.cpp ui/stage_viewport.cpp)
if(MEIHUA_WITH_RENDER AND MEIHUA_WITH_UI)
  add_library(meihua_editor_model STATIC ${MEIHUA_EDITOR_MODEL_SOURCES})
  target_include_directories(meihua_editor_model PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(meihua_editor_model PUBLIC meihua_core meihua_render meihua_export meihua_audio PRIVATE meihua_warnings)

  add_subdirectory(third_party)
  add_library(meihua_ui STATIC ${MEIHUA_UI_SOURCES})
  target_link_libraries(meihua_ui PUBLIC meihua_editor_model meihua_imgui PRIVATE meihua_warnings)
endif()

# ---- perf: what `meihua bench` and the Google Benchmark binaries share -----------
# Thread-CPU timing, the benchmark fixtures and the GPU timer (src/perf), so both time
# the same work the same way. Part of the program: it needs no benchmark library.
set(MEIHUA_PERF_SOURCES src/perf/fixtures.cpp)
if(TARGET meihua_render)
  list(APPEND MEIHUA_PERF_SOURCES src/perf/gpu_timer.cpp)
endif()
add_library(meihua_perf STATIC ${MEIHUA_PERF_SOURCES})
target_include_directories(meihua_perf PUBLIC src)
target_link_libraries(meihua_perf PUBLIC meihua_core PRIVATE meihua_warnings)
if(TARGET meihua_render)
  target_link_libraries(meihua_perf PUBLIC meihua_render)
endif()
target_compile_options(meihua_perf PRIVATE -O3)

# ---- the meihua executable ---------------------------------------------------
# Subcommands register themselves (src/app/cmd_*.cpp), so app sources are linked
# directly into the executable, never through a library that could drop them.
file(GLOB MEIHUA_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(meihua ${MEIHUA_APP_SOURCES})
target_link_libraries(meihua PRIVATE meihua_core meihua_export meihua_audio meihua_perf CLI11::CLI11 meihua_warnings)
if(TARGET meihua_render)
  target_link_libraries(meihua PRIVATE meihua_render)
  target_compile_definitions(meihua PRIVATE MEIHUA_HAS_RENDER=1)
endif()
if(TARGET meihua_ui)
  target_link_libraries(meihua PRIVATE meihua_ui)
  target_compile_definitions(meihua PRIVATE MEIHUA_HAS_UI=1)
endif()

# ---- tests and benchmarks ----------------------------------------------------
add_subdirectory(bench)
if(MEIHUA_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MEIHUA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
