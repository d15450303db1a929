#!/usr/bin/env bash
# Every file meihua writes, on a full file system: a 300 KiB tmpfs this script mounts
# (as root, in a mount namespace of its own so the mount goes with it). Over a good file
# of each kind - PNG frames, a video, a screenshot, an export, a performance - the command
# must exit 1 with one line saying the disk is full, leave the good file byte for byte
# as it was and leave no temporary. Skipped only when it cannot mount and CI is not set.
# Usage: hostile_full_disk.sh MEIHUA SCRATCH_DIR [XVFB_RUN]
set -uo pipefail
meihua=$1 dir=$2 xvfb=${3:-}

if [ -z "${MEIHUA_FULL_DISK_NS:-}" ] && command -v unshare >/dev/null && [ "$(id -u)" -eq 0 ] &&
   unshare -m --propagation private true 2>/dev/null; then
  MEIHUA_FULL_DISK_NS=1 exec unshare -m --propagation private bash "$0" "$@"
fi

rm -rf "$dir"; mkdir -p "$dir/good" "$dir/mnt"
skip_or_fail() {
  if [ -n "${CI:-}" ] && [ "${CI}" != "false" ]; then echo "FAIL: $1 (under CI this test must run)"; exit 1; fi
  echo "skipped: $1"; exit 0
}
[ "$(id -u)" -eq 0 ] || skip_or_fail "not root: cannot mount a tmpfs"
mount -t tmpfs -o size=300k meihua-full "$dir/mnt" 2>/dev/null || skip_or_fail "cannot mount a tmpfs"
m=$dir/mnt
trap 'umount "$m" 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Good files, made on an ordinary disk first.
cd "$dir/good"
"$meihua" render --out frames --frames 0:3 --size 160x90 >/dev/null 2>&1 || fail "cannot render the good frames"
"$meihua" demo --write perf.json >/dev/null || fail "cannot write the good performance"
"$meihua" export --bvh anim.bvh --frames 0:9 >/dev/null || fail "cannot export the good BVH"
have_ffmpeg=0
if command -v ffmpeg >/dev/null; then
  have_ffmpeg=1
  "$meihua" render --out vframes --frames 0:3 --size 64x36 --video video.mp4 >/dev/null 2>&1 || fail "cannot make the good video"
fi

# Copies the good files named into the tmpfs (frames into frames/), then fills it to
# the last byte.
fill_up() {
  rm -rf "${m:?}"/*
  mkdir -p "$m/frames"
  for f in "$@"; do
    case $f in frames/*) cp "$f" "$m/frames/" ;; *) cp "$f" "$m/" ;; esac || fail "cannot copy $f into the tmpfs"
  done
  dd if=/dev/zero of="$m/filler" bs=4096 2>/dev/null
  dd if=/dev/zero of="$m/filler2" bs=1 2>/dev/null
  sync
}

# CMD...: exit 1, exactly one line naming the full disk among what it printed on stderr,
# and GOOD (relative to good/) unchanged at TARGET.
expect_refused() {
  local good=$1 target=$2; shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 1 ] || fail "$* exited $rc (want 1): $err"
  [ "$(grep -c "No space left on device" <<<"$err")" -eq 1 ] && grep -q "^meihua: .*No space left on device" <<<"$err" ||
    fail "$*: no one line of meihua's about the full disk: $err"
  cmp -s "$good" "$target" || fail "$*: $target is no longer the good file"
  if ls -A "$(dirname "$target")" | grep -q 'meihua-tmp'; then fail "$*: left a temporary in $(dirname "$target")"; fi
  echo "refused: $* -> $(grep 'No space' <<<"$err")"
}

fill_up frames/frame_0000?.png
expect_refused frames/frame_00000.png "$m/frames/frame_00000.png" "$meihua" render --out "$m/frames" --frames 0:3 --size 160x90
for f in 1 2 3; do cmp -s "frames/frame_0000$f.png" "$m/frames/frame_0000$f.png" || fail "frame $f was replaced"; done

fill_up perf.json
expect_refused perf.json "$m/perf.json" "$meihua" demo --write "$m/perf.json"

fill_up anim.bvh
expect_refused anim.bvh "$m/anim.bvh" "$meihua" export --bvh "$m/anim.bvh" --frames 0:89

if [ $have_ffmpeg -eq 1 ]; then
  fill_up video.mp4
  expect_refused video.mp4 "$m/video.mp4" "$meihua" render --out "$dir/vframes2" --frames 0:3 --size 64x36 --video "$m/video.mp4"
else
  echo "no ffmpeg: the video case is left out"
fi

if [ -n "$xvfb" ]; then
  # GLIBC_TUNABLES and the display as the editor's own tests start it.
  "$xvfb" -a -s "-screen 0 1280x720x24" "$meihua" edit --screenshot shot.png --after-frames 2 --width 320 --height 240 \
    >/dev/null 2>&1 || fail "cannot take the good screenshot"
  fill_up shot.png
  out=$("$xvfb" -a -s "-screen 0 1280x720x24" "$meihua" edit --screenshot "$m/shot.png" --after-frames 2 --width 320 --height 240 2>&1); rc=$?
  [ $rc -eq 1 ] || fail "edit --screenshot on a full disk exited $rc: $out"
  ! grep -q '^wrote' <<<"$out" || fail "edit said it wrote the screenshot: $out"
  grep -q 'No space left on device' <<<"$out" || fail "edit --screenshot: no line about the full disk: $out"
  cmp -s shot.png "$m/shot.png" || fail "the screenshot was replaced"
  echo "refused: edit --screenshot"
fi
echo "every output kept its good file on the full disk"
