#!/usr/bin/env bash
# render --video with hostile output paths: an apostrophe and spaces must just work, and a
# path crafted to break out of a shell string must create nothing but the video.
# Usage: hostile_video.sh MEIHUA SCRATCH_DIR
set -euo pipefail
meihua=$1 dir=$2
rm -rf "$dir"; mkdir -p "$dir"
if ! command -v ffmpeg >/dev/null; then
  [ "${CI:-}" = true ] && { echo "FAIL: no ffmpeg under CI=true (./run deps installs it)"; exit 1; }
  echo "no ffmpeg: skipped"; exit 0
fi
cd "$dir"
"$meihua" render --out frames --frames 0:2 --size 64x36 --video "Bob's dance.mp4" >/dev/null
[ -s "Bob's dance.mp4" ] || { echo "no Bob's dance.mp4"; exit 1; }
crafted="x'; touch INJECTED; echo '.mp4"
"$meihua" render --out frames2 --frames 0:2 --size 64x36 --video "$crafted" >/dev/null
[ -s "$crafted" ] || { echo "the crafted name was not written as a file"; exit 1; }
[ ! -e INJECTED ] || { echo "the crafted name ran a command"; exit 1; }
# A name ffmpeg could read as an option or a protocol is still a file name.
"$meihua" render --out frames3 --frames 0:1 --size 64x36 --video "-y.mp4" >/dev/null
[ -s "./-y.mp4" ] || { echo "-y.mp4 was not written"; exit 1; }
echo "video paths ok"
