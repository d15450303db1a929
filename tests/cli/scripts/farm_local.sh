#!/usr/bin/env bash
# `meihua farm` without a cluster: a stand-in sbatch records what it is given and prints a
# job id; the test then runs the array script once per task, as Slurm would (with
# SLURM_ARRAY_TASK_ID set), and the video script, and checks the frames against a local
# render, `farm status`, and the MP4 `farm mux` writes (9 frames, with the drum).
# Usage: farm_local.sh MEIHUA
set -euo pipefail
MEIHUA=$1
fail() { echo "farm_local: FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/meihua-farm-local.XXXXXX")
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/bin" "$T/work dir"
cat >"$T/bin/sbatch" <<'EOF2'
#!/bin/sh
printf '%s\n' "$*" >>"$(dirname "$0")/calls"
n=$(wc -l <"$(dirname "$0")/calls")
echo "$((700 + n))"
EOF2
chmod +x "$T/bin/sbatch"

"$MEIHUA" demo --write "$T/perf.json" >/dev/null
sed -i 's/^  "g": \(.*\)$/  "g": \1\n  "audio": "drum.wav",/' "$T/perf.json"
ffmpeg -nostdin -loglevel error -f lavfi -i "sine=frequency=440:duration=1" "$T/drum.wav"
D="$T/work dir/out"
out=$(PATH="$T/bin:$PATH" "$MEIHUA" farm submit "$T/perf.json" --out "$D" --frames 0:8 --chunk 3 --size 160x90 \
  --video "$T/work dir/out.mp4" --sbatch-arg --partition=render)
grep -q "^farm: render job 701: 3 of 3 chunks (array 0-2), frames 0\.\.8" <<<"$out" || fail "submit said: $out"
grep -q "^farm: video job 702 (after job 701): " <<<"$out" || fail "submit said: $out"
grep -q -- "--dependency=afterok:701 .*--partition=render .*video.sbatch" "$T/bin/calls" || fail "sbatch calls: $(cat "$T/bin/calls")"
grep -q '"audio": "audio-drum.wav"' "$D/performance.json" || fail "the copy does not name the drum beside it"
cmp -s "$T/drum.wav" "$D/audio-drum.wav" || fail "the drum was not copied"

# Before any task ran: nothing there, and the video refuses to start.
"$MEIHUA" farm status "$D" | grep -q "0 of 9 frames (0 of 3 chunks complete)" || fail "status before the tasks"
if "$MEIHUA" farm mux "$D" 2>"$T/err"; then fail "mux ran without frames"; fi
grep -q "farm mux: 9 of the 9 frames are missing" "$T/err" || fail "mux said: $(cat "$T/err")"

# The array tasks, run as Slurm runs them (cwd DIR, the task id in the environment).
for task in 0 1 2; do
  (cd "$D" && SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_JOB_ID=701 sh ./render.sbatch) 2>/dev/null || fail "task $task failed"
done
"$MEIHUA" render "$T/perf.json" --out "$T/local" --frames 0:8 --size 160x90 2>/dev/null
for f in $(seq 0 8); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp -s "$D/$name" "$T/local/$name" || fail "$name differs from a local render"
done
"$MEIHUA" farm status "$D" | grep -q "9 of 9 frames (3 of 3 chunks complete)" || fail "status after the tasks"
(cd "$D" && sh ./video.sbatch) >/dev/null || fail "the video script failed"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$T/work dir/out.mp4")
[ "$frames" = 9 ] || fail "out.mp4 has $frames frames"
[ "$(ffprobe -v error -select_streams a -show_entries stream=codec_type -of csv=p=0 "$T/work dir/out.mp4")" = audio ] ||
  fail "out.mp4 has no audio"

# Every frame there: a resubmission without --video has nothing to submit.
out=$(PATH="$T/bin:$PATH" "$MEIHUA" farm submit "$T/perf.json" --out "$D" --frames 0:8 --chunk 3 --size 160x90)
grep -q "every one of the 9 frames is already in" <<<"$out" || fail "resubmission said: $out"
# Other options: every chunk again.
dry=$("$MEIHUA" farm submit "$T/perf.json" --out "$D" --frames 0:8 --chunk 3 --size 160x90 --skinning dqs --dry-run)
grep -q -- "--array=0-2$" <<<"$dry" || fail "a resubmission with other options would not render every chunk"
echo "farm_local: ok"
