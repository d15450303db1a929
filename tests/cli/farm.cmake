# `meihua farm submit|status|mux`: the option checks and the scripts (no cluster needed),
# and a real one-node Slurm cluster started by tests/cli/scripts/farm_slurm.sh.
set(farm_dir ${CMAKE_BINARY_DIR}/test-scratch/farm)
set(farm_check ${CMAKE_CURRENT_LIST_DIR}/scripts/check_output.cmake)

# meihua_farm_cli(NAME RC REGEX ARGS...): `meihua ARGS` exits RC with one line matching REGEX.
function(meihua_farm_cli name rc regex)
  string(REPLACE ";" "|" args "${ARGN}")
  add_test(NAME cli.farm.${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meihua> "-DARGS=${args}" -DRC=${rc}
    "-DREGEX=${regex}" -P ${farm_check})
  set_tests_properties(cli.farm.${name} PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endfunction()

file(MAKE_DIRECTORY ${farm_dir})
file(WRITE ${farm_dir}/a_file "not a folder\n")
set(one_line "^meihua: farm submit: [^\n]*\n$")
meihua_farm_cli(chunk_zero 2 "^meihua: farm submit: --chunk '0' is not a whole number of frames in 1\\.\\.1000000000\n$"
  farm submit --out ${farm_dir}/x --chunk 0 --dry-run)
meihua_farm_cli(chunk_words 2 "^meihua: farm submit: --chunk 'ten' is not a whole number" farm submit --out ${farm_dir}/x --chunk ten --dry-run)
meihua_farm_cli(chunk_huge 2 "--chunk '99999999999999999999' is not" farm submit --out ${farm_dir}/x --chunk 99999999999999999999 --dry-run)
meihua_farm_cli(too_many_chunks 2 "^meihua: farm submit: 1201 chunks are more than the 1000 array tasks Slurm allows by default; use --chunk 2 or more\n$"
  farm submit --out ${farm_dir}/x --chunk 1 --frames 0:1200 --dry-run)
meihua_farm_cli(frames_backwards 2 "^meihua: farm submit: --frames 9:2 needs 0 <= A <= B\n$" farm submit --out ${farm_dir}/x --frames 9:2 --dry-run)
meihua_farm_cli(frames_past_end 2 "^meihua: farm submit: --frames 0:9999999 is past the end: the performance has frames 0\\.\\.[0-9]+ at 30 fps\n$"
  farm submit --out ${farm_dir}/x --frames 0:9999999 --dry-run)
meihua_farm_cli(size_bad 2 "^meihua: farm submit: --size '0x90' is not WxH" farm submit --out ${farm_dir}/x --size 0x90 --dry-run)
meihua_farm_cli(camera_bad 2 "^meihua: farm submit: --camera '10,95,3' is not yaw,pitch,distance" farm submit --out ${farm_dir}/x --camera 10,95,3 --dry-run)
meihua_farm_cli(out_is_a_file 2 "^meihua: farm submit: [^\n]*a_file is not a directory\n$" farm submit --out ${farm_dir}/a_file --dry-run)
meihua_farm_cli(out_percent 2 "may not contain '%'" farm submit --out ${farm_dir}/50%done --dry-run)
add_test(NAME cli.farm.out_empty COMMAND sh -c "$<TARGET_FILE:meihua> farm submit --out '' --dry-run 2>&1 | grep -q -- '--out DIR must not be empty' && { $<TARGET_FILE:meihua> farm submit --out '' --dry-run 2>/dev/null; test $? -eq 2; }")
meihua_farm_cli(video_no_folder 2 "^meihua: farm submit: --video [^\n]*: the folder [^\n]*no-such-folder does not exist\n$"
  farm submit --out ${farm_dir}/x --video ${farm_dir}/no-such-folder/v.mp4 --dry-run)
meihua_farm_cli(video_is_folder 2 "--video [^\n]* exists and is not a regular file" farm submit --out ${farm_dir}/x --video ${farm_dir} --dry-run)
meihua_farm_cli(sbatch_arg_not_option 2 "--sbatch-arg 'gpu' is not one sbatch option" farm submit --out ${farm_dir}/x --sbatch-arg gpu --dry-run)
meihua_farm_cli(sbatch_arg_array 2 "--sbatch-arg --array=1-3: farm sets --array itself" farm submit --out ${farm_dir}/x --sbatch-arg=--array=1-3 --dry-run)
meihua_farm_cli(missing_file 2 "^meihua: farm submit: [^\n]*no-such\\.json[^\n]*\n$" farm submit ${farm_dir}/no-such.json --out ${farm_dir}/x --dry-run)
meihua_farm_cli(status_no_manifest 2 "^meihua: farm status: [^\n]* has no farm\\.json" farm status ${farm_dir})
meihua_farm_cli(status_no_dir 2 "^meihua: farm status: [^\n]*: no such directory\n$" farm status ${farm_dir}/absent)
meihua_farm_cli(mux_no_manifest 2 "^meihua: farm mux: [^\n]* has no farm\\.json" farm mux ${farm_dir})
# The dry run prints both scripts and writes nothing: a 3-chunk array with --requeue, the
# render command of each task, and the video job after it.
meihua_farm_cli(dry_run 0
  "--array=0-2\n#SBATCH --requeue\n.*'render' '[^']*/dry/performance\\.json' '--out' '[^']*/dry' '--size' '160x90' '--quality' 'draft' '--skinning' 'lbs' --frames \"\\$first:\\$last\".*'--dependency=afterok:RENDER_JOB'.*'--partition=render' '--time=5'.*farm mux '[^']*/dry'"
  farm submit --out ${farm_dir}/dry --frames 0:8 --chunk 3 --size 160x90 --video ${farm_dir}/dry.mp4 --sbatch-arg --partition=render --sbatch-arg=--time=5 --dry-run)
add_test(NAME cli.farm.dry_run_writes_nothing COMMAND sh -c "test ! -e '${farm_dir}/dry'")
set_tests_properties(cli.farm.dry_run_writes_nothing PROPERTIES DEPENDS cli.farm.dry_run)
# A folder name with a quote, a space and $(...) stays one word of the script.
meihua_farm_cli(dry_run_quotes 0 "'--out' '[^\n]*/it'\\\\''s \\$\\(id\\)'"
  farm submit --out "${farm_dir}/it's $(id)" --frames 0:2 --chunk 3 --size 160x90 --dry-run)
# Not regular files: a FIFO given as DIR, as the manifest or named like a frame is refused
# or skipped without being opened (nothing hangs); a symlink to a folder is followed.
add_test(NAME cli.farm.fifos COMMAND sh -c "set -e; d='${farm_dir}/fifos'; rm -rf \"$d\"; mkdir -p \"$d/m\" \"$d/s\" \"$d/real\"; mkfifo \"$d/pipe\" \"$d/m/farm.json\" \"$d/s/frame_00001.png\"; ln -s \"$d/real\" \"$d/link\"
  m=$<TARGET_FILE:meihua>
  if timeout 20 $m farm submit --out \"$d/pipe\" --dry-run 2>\"$d/e1\"; then exit 1; else test $? -eq 2; fi; grep -q 'pipe is not a directory' \"$d/e1\"
  if timeout 20 $m farm status \"$d/m\" 2>\"$d/e2\"; then exit 1; else test $? -eq 2; fi; grep -q 'FIFO' \"$d/e2\"
  printf '{\"format\": \"meihua-farm\", \"frames\": {\"first\": 0, \"last\": 2, \"chunk\": 3}, \"size\": [160, 90]}' >\"$d/s/farm.json\"
  timeout 20 $m farm status \"$d/s\" | grep -q '0 of 3 frames (0 of 1 chunks complete)'
  timeout 20 $m farm submit --out \"$d/link\" --frames 0:2 --dry-run | grep -q -- \"--out' '$d/link'\"")
set_tests_properties(cli.farm.fifos PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 120)
# No Slurm: one line, exit 3 (like a missing Vulkan device).
add_test(NAME cli.farm.no_sbatch COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meihua>
  "-DARGS=farm|submit|--out|${farm_dir}/nosb|--frames|0:2" -DRC=3
  "-DREGEX=^meihua: farm submit: no Slurm here \\(sbatch is not on PATH\\)[^\n]*\n$" -P ${farm_check})
set_tests_properties(cli.farm.no_sbatch PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV};PATH=${farm_dir}/empty-path")

if(TARGET meihua_render)
  # The real cluster: 3 chunks with --video, a task killed and requeued, byte-equal frames,
  # the MP4's frames and audio, a resubmission that renders only the damaged chunk. Skips
  # (77) only when slurm-wlm or munge is missing, and never under CI=true.
  add_test(NAME cli.farm.slurm COMMAND ${CMAKE_CURRENT_LIST_DIR}/scripts/farm_slurm.sh $<TARGET_FILE:meihua>)
  set_tests_properties(cli.farm.slurm PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 900
    RUN_SERIAL TRUE)
endif()

if(TARGET meihua_render)
  # Without a cluster: a stand-in sbatch, the array script run once per task as Slurm
  # would, then the video script: frames equal a local render, the MP4 has 9 frames and audio.
  add_test(NAME cli.farm.scripts_run COMMAND ${CMAKE_CURRENT_LIST_DIR}/scripts/farm_local.sh $<TARGET_FILE:meihua>)
  set_tests_properties(cli.farm.scripts_run PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
endif()
