#!/usr/bin/env bash
# Outputs that are FIFOs (or devices) are refused at once, never opened for writing (that
# would block until a reader comes), with one line; `render --video` refuses before it
# renders; and ffmpeg ends with meihua when meihua is killed while ffmpeg runs.
# Usage: hostile_fifo_outputs.sh MEIHUA SCRATCH_DIR [XVFB_RUN]
set -uo pipefail
meihua=$1 dir=$2 xvfb=${3:-}
rm -rf "$dir"; mkdir -p "$dir/out"
cd "$dir"
fail() { echo "FAIL: $*"; exit 1; }

# CODE WANT CMD...: within 60 s, exit CODE and one stderr line containing WANT.
expect() {
  local code=$1 want=$2; shift 2
  local err rc
  err=$(timeout 60 "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -ne 124 ] || fail "$* blocked (killed after 60 s)"
  [ $rc -eq "$code" ] || fail "$* exited $rc (want $code): $err"
  [ "$(grep -cF -- "$want" <<<"$err")" -eq 1 ] || fail "$*: no line '$want' in: $err"
  echo "ok: $* -> $(grep -F -- "$want" <<<"$err")"
}

mkfifo out/frame_00001.png
expect 1 "cannot save over $dir/out/frame_00001.png: is a FIFO (named pipe), not a regular file" \
  "$meihua" render --out "$dir/out" --frames 0:2 --size 64x36
[ -p out/frame_00001.png ] || fail "the FIFO frame was replaced"
[ -s out/frame_00000.png ] || fail "the frames around the FIFO were not written"
expect 1 "is a character device, not a regular file" "$meihua" demo --write /dev/null
[ -c /dev/null ] || fail "/dev/null was replaced"

# --video: checked before any frame is rendered (no frame appears), exit 2.
mkfifo video.mp4
expect 2 "render: --video: cannot save over video.mp4: is a FIFO (named pipe), not a regular file" \
  "$meihua" render --out "$dir/vframes" --frames 0:2 --size 64x36 --video video.mp4
[ ! -e vframes/frame_00000.png ] || fail "render --video FIFO rendered frames before refusing"
ln -s nowhere/v.mp4 dangling.mp4
expect 2 "render: --video: cannot save dangling.mp4: it is a symlink to a file that does not exist" \
  "$meihua" render --out "$dir/vframes" --frames 0:2 --size 64x36 --video dangling.mp4
expect 2 "render: --video: cannot create a temporary file in no/such/folder for v.mp4" \
  "$meihua" render --out "$dir/vframes" --frames 0:2 --size 64x36 --video no/such/folder/v.mp4
[ ! -e vframes/frame_00000.png ] || fail "render --video with a bad path rendered frames before refusing"

if [ -n "$xvfb" ]; then
  mkfifo shot.png
  expect 2 "edit: --screenshot: cannot save over shot.png: is a FIFO (named pipe), not a regular file" \
    "$xvfb" -a -s "-screen 0 1280x720x24" "$meihua" edit --screenshot shot.png --after-frames 2 --width 320 --height 240
  [ -p shot.png ] || fail "the FIFO screenshot was replaced"
fi

# ffmpeg ends with meihua: a stand-in ffmpeg that records its pid and waits; meihua is
# killed (SIGTERM, then SIGKILL in a second round) while it runs.
mkdir -p bin
cat > bin/ffmpeg <<'FAKE'
#!/bin/sh
echo $$ > "$FAKE_FFMPEG_PID"
exec sleep 300
FAKE
chmod +x bin/ffmpeg
for sig in TERM INT KILL; do
  rm -f ffmpeg.pid
  FAKE_FFMPEG_PID=$dir/ffmpeg.pid PATH=$dir/bin:$PATH "$meihua" render --out "$dir/kframes" --frames 0:1 --size 64x36 \
    --video "$dir/k.mp4" >/dev/null 2>&1 &
  render_pid=$!
  for _ in $(seq 600); do [ -s ffmpeg.pid ] && break; sleep 0.1; done
  [ -s ffmpeg.pid ] || { kill -KILL $render_pid; fail "the stand-in ffmpeg never started"; }
  child=$(cat ffmpeg.pid)
  kill -$sig $render_pid
  wait $render_pid 2>/dev/null
  for _ in $(seq 50); do kill -0 "$child" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$child" 2>/dev/null; then kill -KILL "$child"; fail "ffmpeg outlived meihua killed by SIG$sig"; fi
  if ls -A | grep -q 'k.mp4.*meihua-tmp' && [ $sig != KILL ]; then fail "SIG$sig left the video's temporary"; fi
  echo "ok: ffmpeg ended with meihua (SIG$sig)"
done
[ ! -e k.mp4 ] || fail "a killed render left a video"

# An ffmpeg that exits 0 but leaves a broken file (as one does on a full disk): the good
# video stays, one line says what is wrong, exit 1.
printf 'good video\n' > keep.mp4
cat > bin/ffmpeg <<'FAKE'
#!/bin/sh
for a; do out=$a; done
out=${out#file:}
printf '\000\000\000\040ftypisom\000\000\002\000isomiso2avc1mp41\000\000\020\000mdat' > "$out"
exit 0
FAKE
expect 1 "render: ffmpeg did not write a complete $dir/keep.mp4 (it is truncated (the mdat box runs past the end)); the file is as it was" \
  env PATH="$dir/bin:$PATH" "$meihua" render --out "$dir/bframes" --frames 0:1 --size 64x36 --video "$dir/keep.mp4"
[ "$(cat keep.mp4)" = "good video" ] || fail "the broken video replaced the good one"
if ls -A | grep -q 'keep.mp4.*meihua-tmp'; then fail "the broken video's temporary was left"; fi
echo "every FIFO output was refused at once"
