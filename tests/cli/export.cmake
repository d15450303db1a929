# `meihua export`: the demo as .glb, .gltf and .bvh; the files checked by the Khronos
# glTF-Validator (npm gltf-validator, installed by ./run test); bad paths, bad options, and
# a routine with an unreachable jump refused with validate's own lines. Included by
# tests/CMakeLists.txt to add the tests; run with `cmake -P` it is their checker.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(_mh $<TARGET_FILE:meihua>)
  set(_self ${CMAKE_CURRENT_LIST_FILE})
  set(_check ${CMAKE_CURRENT_LIST_DIR}/scripts/check_output.cmake)
  set(_out ${CMAKE_BINARY_DIR}/test-scratch/export)
  function(meihua_export_cli name rc regex)
    string(REPLACE ";" "|" _args "${ARGN}")
    add_test(NAME cli.export_${name} COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} "-DARGS=${_args}" -DRC=${rc}
             "-DREGEX=${regex}" -P ${_check})
    set_tests_properties(cli.export_${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
  endfunction()

  # The demo in all three forms at once; the report names the baked spans and the error.
  add_test(NAME cli.export_demo COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} -DMODE=demo -DOUT=${_out}
           -DDATA=${CMAKE_CURRENT_LIST_DIR}/../data -P ${_self})
  set_tests_properties(cli.export_demo PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" FIXTURES_SETUP export_files)

  find_program(MEIHUA_NODE node)
  set(_validator ${CMAKE_CURRENT_LIST_DIR}/../gltf-validator/validate.cjs)
  if(MEIHUA_NODE)
    add_test(NAME cli.export_gltf_validator COMMAND ${MEIHUA_NODE} ${_validator} ${_out}/demo.glb ${_out}/demo.gltf
             ${_out}/part_linear.glb ${_out}/one_frame.glb ${_out}/small.gltf)
    # 77: the validator's npm package is not installed (./run test installs it).
    set_tests_properties(cli.export_gltf_validator PROPERTIES FIXTURES_REQUIRED export_files SKIP_RETURN_CODE 77)
  else()
    add_test(NAME cli.export_gltf_validator COMMAND ${CMAKE_COMMAND} -E echo "node is not installed")
    set_tests_properties(cli.export_gltf_validator PROPERTIES DISABLED TRUE)
  endif()

  # A routine whose jump its v0 cannot make: export prints exactly validate's lines.
  add_test(NAME cli.export_unreachable_jump COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} -DMODE=unreachable -DOUT=${_out}/unreachable
           -P ${_self})
  set_tests_properties(cli.export_unreachable_jump PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")

  meihua_export_cli(bad_folder 1 "^meihua: export: cannot write /nonexistent-folder/x\\.glb: the folder /nonexistent-folder does not exist\n$"
    export --gltf /nonexistent-folder/x.glb)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-scratch/export_folder.bvh)
  meihua_export_cli(folder_target 1 "cannot write [^\n]*export_folder\\.bvh: it is a folder"
    export --bvh ${CMAKE_BINARY_DIR}/test-scratch/export_folder.bvh)
  meihua_export_cli(nothing 2 "give --gltf OUT.glb\\|OUT.gltf and/or --bvh OUT.bvh" export)
  meihua_export_cli(bad_extension 2 "must end in .glb \\(binary\\) or .gltf" export --gltf ${_out}/x.obj)
  meihua_export_cli(bad_interpolation 2 "--interpolation must be auto, linear or cubicspline, not 'step'"
    export --gltf ${_out}/x.glb --interpolation step)
  meihua_export_cli(bad_units 2 "--units must be m or cm" export --bvh ${_out}/x.bvh --units in)
  meihua_export_cli(units_without_bvh 2 "--units is a BVH option: give --bvh OUT too" export --gltf ${_out}/x.glb --units cm)
  meihua_export_cli(lod_without_gltf 2 "--interpolation and --lod are glTF options" export --bvh ${_out}/x.bvh --lod 12)
  meihua_export_cli(bad_lod 2 "--lod must be in \\[6, 512\\]" export --gltf ${_out}/x.glb --lod 2)
  meihua_export_cli(bad_frames 2 "--frames '9:3' is not A:B" export --gltf ${_out}/x.glb --frames 9:3)
  meihua_export_cli(frames_past_end 2 "--frames 0:999999 is past the end: the performance has frames 0\\.\\.[0-9]+ at 30 fps"
    export --gltf ${_out}/x.glb --frames 0:999999)
  meihua_export_cli(missing_file 2 "nonexistent\\.json: cannot open" export ${CMAKE_CURRENT_LIST_DIR}/../data/nonexistent.json
    --gltf ${_out}/x.glb)
  meihua_export_cli(small_file 0 "wrote [^\n]*small\\.bvh: [0-9]+ bytes; [^\n]*perf_small\\.json, [0-9]+ frames at 10 fps"
    export ${CMAKE_CURRENT_LIST_DIR}/../data/perf_small.json --bvh ${_out}/small.bvh --fps 10 --units cm)

  # The bench section reports the export figures.
  add_test(NAME cli.export_bench COMMAND ${CMAKE_COMMAND} -DEXE=${_mh} -DMODE=bench -P ${_self})
  set_tests_properties(cli.export_bench PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
  return()
endif()

# ---- checker (cmake -P) ----
function(run_meihua)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "demo")
  file(REMOVE_RECURSE ${OUT})
  file(MAKE_DIRECTORY ${OUT})
  run_meihua(export --gltf ${OUT}/demo.glb --interpolation auto --bvh ${OUT}/demo.bvh)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export exited ${rc}\n${out}\n${err}")
  endif()
  foreach(re "wrote [^\n]*demo\\.glb: [0-9]+ bytes; the demo, [0-9.]+ s from 0\\.000 s \\([0-9]+ frames at 30 fps\\)"
             "pelvis translation +[0-9]+ exact pieces; baked +[0-9.]+ of [0-9.]+ s: "
             "other joint rotations +[0-9]+ exact pieces"
             "largest error against `meihua sample`: 0\\.[0-9]+ mm \\([a-z_]+ at [0-9.]+ s\\)"
             "wrote [^\n]*demo\\.bvh: [0-9]+ bytes; the demo, [0-9]+ frames at 30 fps from 0\\.000 s; 21 joints, rotations ZXY"
             "largest error of joint positions rebuilt from it against `meihua sample`: 0\\.[0-9]+ mm")
    if(NOT out MATCHES "${re}")
      message(FATAL_ERROR "stdout does not match ${re}:\n${out}")
    endif()
  endforeach()
  # Under a millimetre everywhere it was measured.
  string(REGEX MATCH "largest error against `meihua sample`: ([0-9.]+) mm" _ "${out}")
  if(CMAKE_MATCH_1 GREATER_EQUAL 1.0)
    message(FATAL_ERROR "largest error ${CMAKE_MATCH_1} mm")
  endif()
  run_meihua(export --gltf ${OUT}/demo.gltf --lod 12)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export .gltf exited ${rc}\n${err}")
  endif()
  run_meihua(export --gltf ${OUT}/part_linear.glb --frames 30:120 --fps 24 --interpolation linear)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "keys: every curve baked at 24 fps \\(linear\\)")
    message(FATAL_ERROR "export --interpolation linear exited ${rc}\n${out}\n${err}")
  endif()
  # One instant (a single key per curve) and a small file with a ballistic jump and holds.
  run_meihua(export --gltf ${OUT}/one_frame.glb --frames 40:40)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export --frames 40:40 exited ${rc}\n${err}")
  endif()
  run_meihua(export ${DATA}/perf_small.json --gltf ${OUT}/small.gltf)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export perf_small.json exited ${rc}\n${err}")
  endif()
  foreach(f demo.glb demo.gltf demo.bvh part_linear.glb one_frame.glb small.gltf)
    if(NOT EXISTS ${OUT}/${f})
      message(FATAL_ERROR "${f} was not written")
    endif()
  endforeach()
  file(READ ${OUT}/demo.glb head LIMIT 4 HEX)
  if(NOT head STREQUAL "676c5446")
    message(FATAL_ERROR "demo.glb does not start with the glTF magic")
  endif()
  file(GLOB left ${OUT}/*tmp*)
  if(left)
    message(FATAL_ERROR "temporary files left: ${left}")
  endif()
  # An export that fails (here: its folder is a file) leaves the old file as it was.
  file(WRITE ${OUT}/keep.glb "old contents")
  run_meihua(export --gltf ${OUT}/keep.glb/inner.glb)
  file(READ ${OUT}/keep.glb kept)
  if(rc EQUAL 0 OR NOT kept STREQUAL "old contents")
    message(FATAL_ERROR "a failed export changed keep.glb or succeeded: ${rc} ${err}")
  endif()
elseif(MODE STREQUAL "unreachable")
  file(REMOVE_RECURSE ${OUT})
  file(MAKE_DIRECTORY ${OUT})
  run_meihua(demo --write ${OUT}/demo.json)
  file(READ ${OUT}/demo.json text)
  # The first jump's launch speed made far too small for its distance.
  string(REGEX MATCH "\"kind\": \"jump\"[^}]*\"v0\": [0-9.]+" jump "${text}")
  if(NOT jump)
    message(FATAL_ERROR "the demo file has no jump with a v0")
  endif()
  string(REGEX REPLACE "\"v0\": [0-9.]+$" "\"v0\": 0.5" slow "${jump}")
  string(REPLACE "${jump}" "${slow}" text "${text}")
  file(WRITE ${OUT}/slow.json "${text}")
  run_meihua(validate ${OUT}/slow.json)
  set(validate_rc ${rc})
  set(validate_err "${err}")
  run_meihua(export ${OUT}/slow.json --gltf ${OUT}/slow.glb)
  if(NOT validate_rc EQUAL 2 OR NOT rc EQUAL 2)
    message(FATAL_ERROR "validate exited ${validate_rc}, export ${rc} (both should be 2)\n${validate_err}\n${err}")
  endif()
  if(NOT validate_err MATCHES "slow\\.json:[0-9]+:[0-9]+: /routine/[0-9]+/v0: [^\n]*jump from [^\n]* is out of reach at v0 0\\.50 m/s: least v0")
    message(FATAL_ERROR "validate's message: ${validate_err}")
  endif()
  if(NOT err STREQUAL validate_err)
    message(FATAL_ERROR "export's message differs from validate's:\n${err}\nvs\n${validate_err}")
  endif()
  if(EXISTS ${OUT}/slow.glb)
    message(FATAL_ERROR "slow.glb was written")
  endif()
elseif(MODE STREQUAL "bench")
  run_meihua(bench --quick --json --only export)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bench exited ${rc}: ${err}")
  endif()
  foreach(key export_demo_ms export_demo_glb_bytes export_demo_max_error_mm export_demo_bvh_ms)
    string(JSON v ERROR_VARIABLE e GET "${out}" ${key})
    if(e OR NOT v GREATER 0)
      message(FATAL_ERROR "${key} missing or not positive in ${out}")
    endif()
  endforeach()
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()

# The default glTF plays in Blender's own importer as `meihua sample` poses it (1 mm).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME cli.export_blender COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/export_blender.sh
    $<TARGET_FILE:meihua> ${CMAKE_BINARY_DIR}/test-scratch/export-blender)
  set_tests_properties(cli.export_blender PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
