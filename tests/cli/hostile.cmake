# Hostile input: files, arguments, saves killed half-way, FIFOs. See tests/data/hostile/.
set(_hostile_scripts ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts)
set(_hostile_scratch ${CMAKE_BINARY_DIR}/test-scratch/hostile)

# >= 80 files, each with its exit code and exact first line (tests/data/hostile/MANIFEST).
add_test(NAME cli.hostile.corpus
  COMMAND bash ${_hostile_scripts}/hostile_corpus.sh $<TARGET_FILE:meihua>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/hostile ${_hostile_scratch}/corpus)

# Odd arguments: each a range, a one-line message and exit 2 (tests/data/hostile/ARGUMENTS).
add_test(NAME cli.hostile.arguments
  COMMAND bash ${_hostile_scripts}/hostile_args.sh $<TARGET_FILE:meihua>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/hostile/ARGUMENTS ${_hostile_scratch}/args)

if(TARGET meihua_ui)
  add_test(NAME cli.hostile.arguments_edit
    COMMAND bash ${_hostile_scripts}/hostile_args.sh $<TARGET_FILE:meihua>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/hostile/ARGUMENTS_EDIT ${_hostile_scratch}/args_edit)
  set_tests_properties(cli.hostile.arguments_edit PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}")
endif()

# SIGKILL during `demo --write` 200 times: always the old or the new complete file.
add_test(NAME cli.hostile.kill_during_save
  COMMAND bash ${_hostile_scripts}/hostile_kill_save.sh $<TARGET_FILE:meihua> ${_hostile_scratch}/kill 200)
set_tests_properties(cli.hostile.kill_during_save PROPERTIES TIMEOUT 300)

# A FIFO as FILE is refused at once by every command that reads a file (a blocking open
# would hang until `timeout` kills it, and the test fails). `edit` only where it is built.
set(_hostile_fifo_commands "'validate' 'sample --t 0' 'render --out $d/out'")
if(TARGET meihua_ui)
  string(APPEND _hostile_fifo_commands " 'edit'")
endif()
add_test(NAME cli.hostile.fifo COMMAND bash -c "
  set -u; d='${_hostile_scratch}/fifo'; rm -rf \"$d\"; mkdir -p \"$d\"; mkfifo \"$d/f.json\"
  want=\"$d/f.json: is a FIFO (named pipe), not a regular file\"
  for cmd in ${_hostile_fifo_commands}; do
    got=$(timeout 10 $<TARGET_FILE:meihua> $cmd \"$d/f.json\" 2>&1 >/dev/null | head -n 1); rc=$?
    code=$(timeout 10 $<TARGET_FILE:meihua> $cmd \"$d/f.json\" >/dev/null 2>&1; echo $?)
    case \"$got\" in *\"$want\"*) ;; *) echo \"$cmd: got '$got'\"; exit 1 ;; esac
    [ \"$code\" -eq 2 ] || { echo \"$cmd: exit $code, want 2\"; exit 1; }
  done
  echo 'every command refused the FIFO'")
set_tests_properties(cli.hostile.fifo PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 120)

# render --video runs ffmpeg with an argument vector: a path with an apostrophe works and
# a crafted path runs nothing of its own.
add_test(NAME cli.hostile.video_path COMMAND bash ${_hostile_scripts}/hostile_video.sh $<TARGET_FILE:meihua>
         ${_hostile_scratch}/video)
set_tests_properties(cli.hostile.video_path PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 600)

# render --size states the memory a size needs and refuses what the machine cannot hold
# (here: an address-space limit of 4 GB against the ~11 GB of 16384x16384).
add_test(NAME cli.hostile.render_memory COMMAND bash -c "
  ulimit -v 4000000
  msg=$($<TARGET_FILE:meihua> render --out '${_hostile_scratch}/mem' --size 16384x16384 2>&1 >/dev/null); rc=$?
  echo \"$msg\"
  [ $rc -eq 2 ] && case \"$msg\" in *'--size 16384x16384 needs about '*' GB of memory; this machine has '*' GB available'*) exit 0 ;; esac
  exit 1")
set_tests_properties(cli.hostile.render_memory PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 60)

# The memory estimate behind that refusal, size by size, at both qualities and for many
# frames: each one line with the figure, exit 2, nothing created (under a 1 GB limit).
add_test(NAME cli.hostile.render_memory_sizes COMMAND bash ${_hostile_scripts}/hostile_render_memory.sh
         $<TARGET_FILE:meihua> ${_hostile_scratch}/render_memory_sizes)
set_tests_properties(cli.hostile.render_memory_sizes PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 120)

# Out of memory is one line and exit 1, never an abort: an 8 MB file under a 400 MB limit.
add_test(NAME cli.hostile.out_of_memory COMMAND bash -c "
  d='${_hostile_scratch}/oom'; rm -rf \"$d\"; mkdir -p \"$d\"
  $<TARGET_FILE:meihua> demo --write \"$d/big.json\" --min-keys 60000 >/dev/null || exit 1
  for limit in 400000 300000 250000; do
    out=$(ulimit -v $limit; $<TARGET_FILE:meihua> validate \"$d/big.json\" 2>&1); rc=$?
    echo \"ulimit -v $limit: exit $rc: $out\"
    case $rc in
      0) [ \"$out\" = ok ] || exit 1 ;;
      1) [ \"$out\" = 'meihua: out of memory' ] || exit 1 ;;
      *) exit 1 ;;
    esac
  done")
set_tests_properties(cli.hostile.out_of_memory PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 120)

# `sample --fps N --json` streams its frames: the demo at 1000 fps (44 000 frames, ~1 GB
# when they were all kept) under a 600 MB address-space limit, output checked at its ends.
add_test(NAME cli.hostile.sample_streams COMMAND bash -c "
  set -o pipefail
  ends=$( (ulimit -v 600000; $<TARGET_FILE:meihua> sample --fps 1000 --json) | { head -c 12; tail -c 3; } ) || exit 1
  echo \"$ends\"
  [ \"$ends\" = '{\"poles\":[{\"]}' ]")
set_tests_properties(cli.hostile.sample_streams PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)

# Every output on a full file system (a 300 KiB tmpfs mounted as root): exit 1, one
# line, the good file it would have replaced intact, no temporary. Skipped only when it
# cannot mount outside CI.
set(_hostile_xvfb "")
if(TARGET meihua_ui)
  find_program(MEIHUA_XVFB_RUN xvfb-run)
  if(MEIHUA_XVFB_RUN)
    set(_hostile_xvfb ${MEIHUA_XVFB_RUN})
  endif()
endif()
add_test(NAME cli.hostile.full_disk COMMAND bash ${_hostile_scripts}/hostile_full_disk.sh $<TARGET_FILE:meihua>
         ${_hostile_scratch}/full_disk ${_hostile_xvfb})
set_tests_properties(cli.hostile.full_disk PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV};GLIBC_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
                     TIMEOUT 600 SKIP_REGULAR_EXPRESSION "^skipped: ")

# FIFOs and devices as outputs: refused at once with one line; ffmpeg ends with meihua.
add_test(NAME cli.hostile.fifo_outputs COMMAND bash ${_hostile_scripts}/hostile_fifo_outputs.sh $<TARGET_FILE:meihua>
         ${_hostile_scratch}/fifo_outputs ${_hostile_xvfb})
set_tests_properties(cli.hostile.fifo_outputs PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV};GLIBC_TUNABLES=${MEIHUA_XVFB_TUNABLES}"
                     TIMEOUT 600)

# validate and export read their file once (an inotify watch counts the opens).
add_executable(hostile_read_once ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_read_once.cpp)
target_link_libraries(hostile_read_once PRIVATE meihua_warnings)
add_test(NAME cli.hostile.read_once COMMAND bash -c "
  set -e; d='${_hostile_scratch}/read_once'; rm -rf \"$d\"; mkdir -p \"$d\"
  $<TARGET_FILE:meihua> demo --write \"$d/perf.json\" >/dev/null
  $<TARGET_FILE:hostile_read_once> $<TARGET_FILE:meihua> \"$d/perf.json\" \"$d\"")
set_tests_properties(cli.hostile.read_once PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 120)

# Messages that say what is true and exit 2 for bad input (a truncated OGG, --bpm with
# --fit-to-drum and a drum, -0, a rhythm change past 24 h).
if(TARGET meihua_make_drum)
  add_test(NAME cli.hostile.messages COMMAND bash ${_hostile_scripts}/hostile_messages.sh $<TARGET_FILE:meihua>
           $<TARGET_FILE:meihua_make_drum> ${_hostile_scratch}/messages)
  set_tests_properties(cli.hostile.messages PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
endif()

# Loading stays within 10 times the file (peak resident memory, the process included):
# a 16 MiB array of zeros (8 million values of two bytes, the loader's worst shape) and
# the demo repeated to 38 MB. And unknown top-level fields cost linear time: 200 000 of
# them are reported (the first 20 and a count) well inside the timeout.
add_executable(hostile_peak_memory ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_peak_memory.cpp)
target_link_libraries(hostile_peak_memory PRIVATE meihua_warnings)
add_test(NAME cli.hostile.load_memory COMMAND bash -c "
  set -e; d='${_hostile_scratch}/load_memory'; rm -rf \"$d\"; mkdir -p \"$d\"
  { printf '{\"format\":\"meihua-performance\",\"version\":2,\"x\":['; yes 0, | head -n 8388600 | tr -d '\\n'; printf '0]}'; } > \"$d/zeros.json\"
  $<TARGET_FILE:hostile_peak_memory> 10 \"$d/zeros.json\" 2 $<TARGET_FILE:meihua> validate \"$d/zeros.json\"
  $<TARGET_FILE:meihua> demo --write \"$d/big.json\" --min-keys 200000 >/dev/null
  $<TARGET_FILE:hostile_peak_memory> 10 \"$d/big.json\" 0 $<TARGET_FILE:meihua> validate \"$d/big.json\"")
set_tests_properties(cli.hostile.load_memory PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
add_test(NAME cli.hostile.unknown_fields COMMAND bash -c "
  set -e; d='${_hostile_scratch}/unknown_fields'; rm -rf \"$d\"; mkdir -p \"$d\"
  $<TARGET_FILE:meihua> demo --write \"$d/demo.json\" >/dev/null
  { printf '{'; seq -f '\"x%06g\":1,' 0 199999 | tr -d '\\n'; tail -c +2 \"$d/demo.json\"; } > \"$d/unknown.json\"
  out=$($<TARGET_FILE:meihua> validate \"$d/unknown.json\" 2>&1 >/dev/null) && exit 1
  echo \"$out\" | head -n 2; echo \"$out\" | tail -n 1
  [ \"$(echo \"$out\" | wc -l)\" -eq 21 ] || exit 1
  echo \"$out\" | head -n 1 | grep -q '/x000000: unknown field \"x000000\"' || exit 1
  [ \"$(echo \"$out\" | tail -n 1)\" = \"$d/unknown.json: ... and 199980 more errors\" ]")
set_tests_properties(cli.hostile.unknown_fields PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 30)

# A BVH export streams into its file: the peak resident memory of exporting some 300 MB
# of BVH (a 2 h performance at 60 fps) stays under 0.7 times the file it writes (holding the text
# whole, as before, was more than the file).
add_test(NAME cli.hostile.bvh_streams COMMAND bash -c "
  set -e; d='${_hostile_scratch}/bvh_streams'; rm -rf \"$d\"; mkdir -p \"$d\"
  $<TARGET_FILE:meihua> demo --write \"$d/long.json\" --min-keys 60000 >/dev/null
  $<TARGET_FILE:meihua> export \"$d/long.json\" --bvh \"$d/out.bvh\" --fps 60 >/dev/null
  $<TARGET_FILE:hostile_peak_memory> 0.7 \"$d/out.bvh\" 0 $<TARGET_FILE:meihua> export \"$d/long.json\" --bvh \"$d/out.bvh\" --fps 60")
set_tests_properties(cli.hostile.bvh_streams PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)

# A glTF export is serialised straight into its file: at --lod 256 (a 112 MB .glb) the
# peak stays under 4 times the file (a second copy of the asset in memory was more).
add_test(NAME cli.hostile.gltf_memory COMMAND bash -c "
  set -e; d='${_hostile_scratch}/gltf_memory'; rm -rf \"$d\"; mkdir -p \"$d\"
  $<TARGET_FILE:meihua> export --gltf \"$d/big.glb\" --lod 256 --frames 0:0 >/dev/null
  $<TARGET_FILE:hostile_peak_memory> 4 \"$d/big.glb\" 0 $<TARGET_FILE:meihua> export --gltf \"$d/big.glb\" --lod 256 --frames 0:0")
set_tests_properties(cli.hostile.gltf_memory PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
