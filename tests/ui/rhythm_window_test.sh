#!/usr/bin/env bash
# Window test of the rhythm controls as a new user meets them: under Xvfb, real mouse and
# keyboard input (xdotool) on `meihua edit` with the demo performance naming a drum
# recording (100 BPM, written by MEIHUA_MAKE_DRUM). The editor loads the drum and finds
# its beats; View > Rhythm panel, "Fit the routine to the drum" puts every contact on a
# beat; View > Routine panel, the first jump selected, its exaggeration typed in (ctrl+
# click on the slider); space plays it with the sound (SDL's dummy device under Xvfb:
# the stream runs, nothing is heard) and stops; ctrl+S saves; ctrl+Q quits. Then the
# saved file validates and holds the fitted tempo map and the jump's exaggeration, and
# `meihua render --video` makes an MP4 whose audio stream (ffprobe) lasts as long as
# its video. Every step waits for the state it expects (the editor prints it with
# --print-geometry) instead of sleeping a fixed time.
#
#   rhythm_window_test.sh MEIHUA WORK_DIR
# Exit 0 pass, 1 fail, 77 skipped (no xvfb-run / xdotool / ffprobe).
set -euo pipefail
MEIHUA=$1
WORK=$2

# shellcheck source=tests/ui/window_test_common.sh
. "$(dirname "$0")/window_test_common.sh"
command -v ffprobe >/dev/null 2>&1 || skip_or_fail "ffprobe is not installed (./run deps)"
run_under_xvfb "$WORK" "$0" "$@"

LOG="$WORK/editor.log"
PID=""
fail() {
  echo "FAIL: $*"
  [ -f "$LOG" ] && grep -E '^geometry (status|rhythm)' "$LOG" | tail -n 3
  command -v import >/dev/null 2>&1 && import -window root "$WORK/failure.png" 2>/dev/null && echo "screen: $WORK/failure.png"
  [ -n "$PID" ] && kill "$PID" 2>/dev/null
  exit 1
}
# Field NAME of the last line starting "geometry PREFIX" (lines are "name value" pairs).
field_of() { last "$1" | awk -v k="$2" '{ for (i = 2; i < NF; i++) if ($i == k) { print $(i + 1); exit } }'; }
# Waits up to $3 seconds (default 60) until awk condition $2 holds for the value of field
# $1 of the rhythm or direct state line ("rhythm:bpm", "direct state:playhead").
wait_for() {
  local prefix=${1%%:*} key=${1#*:} cond=$2 limit=$(( ${3:-60} * 5 )) v
  for _ in $(seq 1 "$limit"); do
    v=$(field_of "$prefix" "$key")
    [ -n "$v" ] && awk -v v="$v" "BEGIN { exit !($cond) }" && return 0
    kill -0 "$PID" 2>/dev/null || fail "the editor exited while waiting for $1 ($cond)"
    sleep 0.2
  done
  fail "timed out waiting for $1: '$(field_of "$prefix" "$key")' is not ($cond)"
}
status_has() {
  for _ in $(seq 1 150); do
    last status | grep -q "$1" && return 0
    sleep 0.2
  done
  fail "the status never said '$1': $(last status)"
}

# ---- a demo performance naming a 40 s drum at 100 BPM ----
cd "$WORK"
"$MEIHUA" demo --write perf.json >/dev/null || fail "meihua demo --write failed"
[ -n "${MEIHUA_MAKE_DRUM:-}" ] || fail "MEIHUA_MAKE_DRUM (the drum writer) is not set"
"$MEIHUA_MAKE_DRUM" drum.wav 100 40 drum >/dev/null || fail "cannot write the drum track"
sed -i '0,/^{/s//{\n  "audio": "drum.wav",/' perf.json
"$MEIHUA" validate perf.json >/dev/null || fail "the performance naming the drum does not validate"
# The first jump of the routine (items are one a line in the file).
JUMP=$(awk '/^  "routine": \[/ { r = 1; i = 0; next } r && /^  \]/ { exit } r { if ($0 ~ /"kind": "jump"/) { print i; exit } i++ }' perf.json)
[ -n "$JUMP" ] || fail "the demo routine has no jump"

SDL_AUDIODRIVER=dummy "$MEIHUA" edit perf.json --print-geometry --no-recover > "$LOG" 2>&1 &
PID=$!
for _ in $(seq 1 300); do
  grep -q '^geometry end' "$LOG" 2>/dev/null && break
  kill -0 $PID 2>/dev/null || fail "the editor exited early"
  sleep 0.2
done
grep -q '^geometry end' "$LOG" || fail "the editor never drew a frame"
WID=$(xdotool search --sync --onlyvisible --name "meihua edit" | head -n 1)
[ -n "$WID" ] || fail "cannot find the editor window"
xdotool windowfocus --sync "$WID" || true
settle 1

# ---- 1. the drum loads and its beats are found ----
wait_for rhythm:audio "v == 1"
wait_for rhythm:beats "v > 99 && v < 101"
echo "the drum loaded: beats at $(field_of rhythm beats) BPM"

# ---- 2. Rhythm panel: fit the routine to the drum ----
click menu_View
click menu_rhythm_panel
click fit_to_drum
status_has "fitted"
WORST=$(last status | grep -o 'within [0-9.]* ms' | grep -o '[0-9.]*' | head -n 1)
FPS=$(grep '^geometry timeline' "$LOG" | tail -n 1 | awk '{ print $NF }')
awk -v w="$WORST" -v f="$FPS" 'BEGIN { exit !(w != "" && w < 500 / f) }' ||
  fail "after the fit a contact is $WORST ms from a beat (half a frame is $(awk -v f="$FPS" 'BEGIN { print 500 / f }') ms)"
wait_for rhythm:bpm "v > 99 && v < 101"
echo "fitted to the drum: every contact within $WORST ms of a beat, tempo $(field_of rhythm bpm) BPM"

# ---- 3. Routine panel: the first jump, exaggeration 1.8 typed in ----
click menu_View
click menu_routine_panel
# The list scrolls: wheel down over it until the jump's row is inside its visible part.
read -r LX LY < <(rect_centre routine_items)
for _ in $(seq 1 30); do
  read -r _ IY < <(rect_centre "item_$JUMP")
  inside=$(grep -E "^geometry direct rect routine_items " "$LOG" | tail -n 1 |
    awk -v y="$IY" '{ exit !(y > $(NF-2) + 4 && y < $NF - 4) }' && echo 1 || echo 0)
  [ "$inside" = 1 ] && break
  xdotool mousemove "$LX" "$LY"; xdotool click 5; settle 0.5
done
click "item_$JUMP"
wait_for "direct state:items" "v == $JUMP"
read -r X Y < <(rect_centre item_exaggeration)
xdotool mousemove "$X" "$Y"; settle 0.3
xdotool keydown ctrl; settle 0.3
xdotool mousedown 1; settle 0.25
xdotool mouseup 1; settle 0.3
xdotool keyup ctrl; settle
xdotool key ctrl+a; settle 0.3
xdotool type --delay 120 "1.8"; settle 0.3
press Return
for _ in $(seq 1 100); do last status | grep -q . && [ "$(field_of "direct state" dirty)" = 1 ] && break; sleep 0.2; done
[ "$(field_of "direct state" dirty)" = 1 ] || fail "typing the jump's exaggeration changed nothing"
echo "routine[$JUMP]: exaggeration typed in ($(last status | cut -c17-))"

# ---- 4. play it with the sound, stop ----
press space
wait_for "direct state:playing" "v == 1"
wait_for "direct state:playhead" "v > 1.0"
SOUND=$(field_of rhythm sound)
press space
wait_for "direct state:playing" "v == 0"
[ "$SOUND" = 1 ] || fail "the drum did not play while the routine played (sound $SOUND)"
echo "played to $(field_of "direct state" playhead) s with the drum"
command -v import >/dev/null 2>&1 && import -window root "$WORK/rhythm_window.png" 2>/dev/null || true

# ---- 5. save, quit ----
press ctrl+s
wait_for "direct state:dirty" "v == 0"
press ctrl+q
for _ in $(seq 1 100); do kill -0 "$PID" 2>/dev/null || break; sleep 0.2; done
kill -0 "$PID" 2>/dev/null && fail "ctrl+Q did not quit"
wait "$PID" 2>/dev/null || fail "the editor exited with an error: $(grep -v '^geometry' "$LOG" | tail -n 3)"
PID=""

# ---- 6. the file: it validates, the fit and the exaggeration are in it ----
"$MEIHUA" validate perf.json >/dev/null || fail "the saved performance does not validate"
grep -q '"audio": "drum.wav"' perf.json || fail "the save lost the audio reference"
grep -q '"tempo"' perf.json || fail "the saved file has no tempo map"
LINE=$(awk -v j="$JUMP" '/^  "routine": \[/ { r = 1; i = 0; next } r && /^  \]/ { exit } r { if (i == j) { print; exit } i++ }' perf.json)
echo "$LINE" | grep -q '"kind": "jump"' || fail "routine[$JUMP] is no longer the jump: $LINE"
echo "$LINE" | grep -Eq '"exaggerate": 1\.8[0-9]*[,}]' || fail "routine[$JUMP] was not saved with exaggeration 1.8: $LINE"
echo "saved: $LINE"

# ---- 7. an MP4 with the drum in it ----
"$MEIHUA" render perf.json --out frames --frames 0:44 --size 320x180 --video dance.mp4 > render.log 2>&1 ||
  fail "render --video failed: $(tail -n 2 render.log)"
AUDIO=$(ffprobe -v error -select_streams a:0 -show_entries stream=codec_type,duration -of csv=p=0 dance.mp4 || true)
VIDEO=$(ffprobe -v error -select_streams v:0 -show_entries stream=duration -of csv=p=0 dance.mp4 || true)
echo "$AUDIO" | grep -q '^audio' || fail "the MP4 has no audio stream"
A=$(echo "$AUDIO" | cut -d, -f2)
awk -v a="$A" -v v="$VIDEO" 'BEGIN { exit !(a > 0 && v > 0 && a > v - 0.1 && a < v + 0.1) }' ||
  fail "the MP4's audio lasts $A s, its video $VIDEO s"
echo "dance.mp4: video $VIDEO s, the drum's audio $A s"
echo "PASS"
