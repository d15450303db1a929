# `meihua render --quality draft|final` and `--camera follow` (lavapipe, validation on).
set(rq_dir ${CMAKE_BINARY_DIR}/test-scratch/render-quality)
# --quality final anti-aliases: closer to a 16-samples-a-pixel reference than draft is.
add_test(NAME cli.render.quality_final COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/render_quality_final.sh
  $<TARGET_FILE:meihua> ${rq_dir}/quality)
set_tests_properties(cli.render.quality_final PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
add_test(NAME cli.render.quality_bad COMMAND sh -c
  "$<TARGET_FILE:meihua> render --out ${rq_dir}/bad --quality best 2>&1 | grep -- '--quality' && { $<TARGET_FILE:meihua> render --out ${rq_dir}/bad --quality best; test $? -eq 2; }")
set_tests_properties(cli.render.quality_bad PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
# The followed frames differ from the stage framing (the camera moved to the performer),
# and a frame does not depend on where its range starts: frame 300 of 300:301 is frame 300
# of 290:300 (the performer's framing itself is checked in render.CameraFollow.*).
add_test(NAME cli.render.camera_follow COMMAND sh -c
  "rm -rf ${rq_dir}/follow ${rq_dir}/follow_late ${rq_dir}/stage && $<TARGET_FILE:meihua> render --out ${rq_dir}/follow --camera follow --frames 300:301 --size 320x180 && $<TARGET_FILE:meihua> render --out ${rq_dir}/follow_late --camera follow --frames 290:300 --size 320x180 && $<TARGET_FILE:meihua> render --out ${rq_dir}/stage --frames 300:300 --size 320x180 && test -s ${rq_dir}/follow/frame_00301.png && ! cmp -s ${rq_dir}/follow/frame_00300.png ${rq_dir}/stage/frame_00300.png && cmp ${rq_dir}/follow/frame_00300.png ${rq_dir}/follow_late/frame_00300.png")
set_tests_properties(cli.render.camera_follow PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
# A render shows the scene only: the editor's arc of the jump coming next (frame 400 is
# in the first jump) is drawn only with --overlays.
add_test(NAME cli.render.overlays_only_when_asked COMMAND sh -c
  "rm -rf ${rq_dir}/plain ${rq_dir}/overlays && $<TARGET_FILE:meihua> render --out ${rq_dir}/plain --frames 400:400 --size 320x180 && $<TARGET_FILE:meihua> render --out ${rq_dir}/overlays --overlays --frames 400:400 --size 320x180 && test -s ${rq_dir}/plain/frame_00400.png && ! cmp -s ${rq_dir}/plain/frame_00400.png ${rq_dir}/overlays/frame_00400.png")
set_tests_properties(cli.render.overlays_only_when_asked PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
