# Renders split into ranges splice: every frame of a range is byte for byte the frame a
# longer render draws (the follow camera is a function of the frame's time), on lavapipe
# with validation on.
#
# Run as `cmake -DEXE=... -DDIR=... -DWHOLE=A:B -DPARTS=a:b,c:d,... [-DCAMERA=follow] -P render_splice.cmake`.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED EXE AND DEFINED WHOLE)
  set(cam_args "")
  if(DEFINED CAMERA)
    set(cam_args --camera ${CAMERA})
  endif()
  file(REMOVE_RECURSE ${DIR})
  execute_process(COMMAND ${EXE} render --out ${DIR}/whole --frames ${WHOLE} --size 160x90 ${cam_args}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "render --frames ${WHOLE} failed (${rc}): ${err}")
  endif()
  string(REPLACE "," ";" parts "${PARTS}")
  set(checked 0)
  foreach(part ${parts})
    execute_process(COMMAND ${EXE} render --out ${DIR}/parts --frames ${part} --size 160x90 ${cam_args}
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "render --frames ${part} failed (${rc}): ${err}")
    endif()
  endforeach()
  file(GLOB whole_frames RELATIVE ${DIR}/whole ${DIR}/whole/frame_*.png)
  file(GLOB part_frames RELATIVE ${DIR}/parts ${DIR}/parts/frame_*.png)
  list(LENGTH whole_frames n_whole)
  list(LENGTH part_frames n_parts)
  if(n_whole EQUAL 0 OR NOT n_whole EQUAL n_parts)
    message(FATAL_ERROR "${n_whole} frames from the whole render, ${n_parts} from the parts")
  endif()
  foreach(f ${whole_frames})
    file(SHA256 ${DIR}/whole/${f} a)
    file(SHA256 ${DIR}/parts/${f} b)
    if(NOT a STREQUAL b)
      message(FATAL_ERROR "${f} differs between --frames ${WHOLE} and the parts ${PARTS}")
    endif()
    math(EXPR checked "${checked} + 1")
  endforeach()
  message(STATUS "${checked} frames equal byte for byte")
  return()
endif()

if(TARGET meihua_render)
  set(splice_dir ${CMAKE_BINARY_DIR}/test-scratch/render-splice)
  # The follow camera: a range's first frame is the frame a longer render draws there.
  add_test(NAME cli.render.follow_splices COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meihua> -DDIR=${splice_dir}/follow
    -DWHOLE=300:359 -DPARTS=300:331,332:359 -DCAMERA=follow -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render.follow_splices PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 600)
  # A 90-frame render in three chunks equals one render of the same 90 frames.
  add_test(NAME cli.render.chunks_splice COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meihua> -DDIR=${splice_dir}/chunks
    -DWHOLE=120:209 -DPARTS=120:149,150:179,180:209 -DCAMERA=follow -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli.render.chunks_splice PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 600)
endif()
