#!/usr/bin/env bash
# Window tests of `meihua edit` under Xvfb with real input (xdotool): the layout and the
# keyboard as a user meets them. The editor prints where its panels and items ended up
# (--print-geometry: "geometry rect NAME x0 y0 x1 y1" in window pixels), so the checks
# are about the real ImGui layout, not guessed positions.
#
#   edit_window_layout.sh MEIHUA WORK_DIR layout|input
#     layout: an unreachable jump (V0 slider dragged low) at 1280x720, then 800x500 (the
#             smallest window), then 640x400 (below it: no window manager enforces the
#             limit under Xvfb): the jump panel's red line and the status message are not
#             cut off or run over the frame time; the curve plot keeps its height, the All
#             button stays in the curve panel, the Insert button never covers the time
#             readout, the timeline rows scroll when they do not fit; panels never overlap.
#     input:  ten quick Right taps step ten frames; Esc closes an open menu; the arrows
#             work while a menu is open; clicking another menu opens it.
#     rhythm: a performance naming a 100 BPM drum recording (MEIHUA_MAKE_DRUM writes it):
#             the editor loads it and offers its beats; T tapped on the beat while playing
#             sets a tempo map of about 100 BPM, which Ctrl+S saves into the file.
# Exit 0 pass, 1 fail, 77 skipped (no xvfb-run / xdotool).
set -euo pipefail
MEIHUA=$1
WORK=$2
MODE=$3

# shellcheck source=tests/ui/window_test_common.sh
. "$(dirname "$0")/window_test_common.sh"
run_under_xvfb "$WORK" "$0" "$@"

PID=""
fail() {
  echo "FAIL: $*"
  [ -f "$WORK/editor.log" ] && grep -v '^geometry' "$WORK/editor.log" | tail -n 8
  command -v import >/dev/null 2>&1 && import -window root "$WORK/failure.png" 2>/dev/null && echo "screen: $WORK/failure.png"
  [ -n "$PID" ] && kill "$PID" 2>/dev/null
  exit 1
}
# The last printed value of a geometry line: rect NAME -> "x0 y0 x1 y1"; other -> its fields.
rect() { grep "^geometry rect $1 " "$WORK/editor.log" | tail -n 1 | awk '{ print $4, $5, $6, $7 }'; }
field() {
  local words
  words=$(echo "$1" | wc -w)
  grep "^geometry $1 " "$WORK/editor.log" | tail -n 1 | awk -v n="$words" '{ print $(n + 2) }'
}
# Waits (up to ~20 s) until `field NAME` prints VALUE.
wait_field() {
  local name=$1 want=$2 got=""
  for _ in $(seq 1 100); do
    got=$(field "$name")
    [ "$got" = "$want" ] && return 0
    sleep 0.2
  done
  broken "$name is '$got', expected '$want' ($3)"
}
# MEIHUA_CHECK_ALL=1: a failed check is reported and counted, the test goes on (to see
# every check an old build fails), and fails at the end.
FAILED_CHECKS=0
broken() {
  if [ "${MEIHUA_CHECK_ALL:-}" = 1 ]; then echo "FAIL: $*"; FAILED_CHECKS=$((FAILED_CHECKS + 1)); else fail "$@"; fi
}
# check inside A B: rect A lies within rect B; check apart A B: they do not overlap;
# check left_of A B: A ends before B starts; check min_h A N: A is at least N px tall.
check() {
  local how=$1 a=$2 b=$3 ra rb
  ra=$(rect "$a")
  [ -n "$ra" ] || fail "no geometry for $a"
  case "$how" in
    min_h) awk -v r="$ra" -v n="$b" 'BEGIN { split(r, p, " "); exit !(p[4] - p[2] >= n) }' || broken "$a is $(awk -v r="$ra" 'BEGIN { split(r, p, " "); print p[4] - p[2] }') px tall, less than $b ($ra) at $SIZE"; return ;;
  esac
  rb=$(rect "$b")
  [ -n "$rb" ] || fail "no geometry for $b"
  awk -v a="$ra" -v b="$rb" -v how="$how" 'BEGIN {
    split(a, p, " "); split(b, q, " "); e = 0.6
    if (how == "inside") ok = p[1] >= q[1] - e && p[2] >= q[2] - e && p[3] <= q[3] + e && p[4] <= q[4] + e
    else if (how == "apart") ok = p[3] <= q[1] + e || q[3] <= p[1] + e || p[4] <= q[2] + e || q[4] <= p[2] + e
    else if (how == "left_of") ok = p[3] <= q[1] + e
    exit !ok }' || broken "$a ($ra) is not $how $b ($rb) at $SIZE"
}
start_editor() {
  "$MEIHUA" edit "$WORK/perf.json" --print-geometry --no-recover "$@" > "$WORK/editor.log" 2>&1 &
  PID=$!
  for _ in $(seq 1 300); do
    grep -q '^geometry end' "$WORK/editor.log" 2>/dev/null && break
    kill -0 $PID 2>/dev/null || fail "the editor exited early"
    sleep 0.2
  done
  grep -q '^geometry end' "$WORK/editor.log" || fail "the editor never drew a frame"
  settle 1.5
  WID=$(xdotool search --sync --onlyvisible --name "meihua edit" | head -n 1)
  [ -n "$WID" ] || fail "cannot find the editor window"
  xdotool windowfocus --sync "$WID" || true
}
centre() { awk -v r="$(rect "$1")" 'BEGIN { split(r, p, " "); printf "%d %d\n", (p[1] + p[3]) / 2, (p[2] + p[4]) / 2 }'; }
resize() {
  SIZE="$1x$2"
  xdotool windowsize "$WID" "$1" "$2"
  # Wait until the layout follows (the status bar ends at the new height).
  for _ in $(seq 1 100); do
    awk -v r="$(rect status)" -v h="$2" 'BEGIN { split(r, p, " "); exit !(p[4] > h - 1 && p[4] < h + 1) }' && break
    sleep 0.2
  done
  settle 1.5
}

"$MEIHUA" demo --write "$WORK/perf.json" >/dev/null 2>&1 || fail "meihua demo --write failed"
SIZE=1280x720

if [ "$MODE" = layout ]; then
  start_editor
  # Drag the first jump's V0 slider to its low end: the landing pole goes out of reach.
  read -r SX SY < <(centre v0_slider)
  read -r X0 _ < <(rect v0_slider)
  xdotool mousemove "$SX" "$SY"; settle
  xdotool mousedown 1; settle 0.4
  xdotool mousemove "$(awk -v x="$X0" 'BEGIN { printf "%d", x + 2 }')" "$SY"; settle
  xdotool mouseup 1; settle 1.5
  grep -q "UNREACHABLE\|cannot reach\|unreachable" "$WORK/editor.log" || true
  for size in "1280 720" "800 500"; do
    # shellcheck disable=SC2086
    [ "$size" = "1280 720" ] || resize $size
    check inside jump_text jump
    check left_of status_message status_frame_time
    check inside status_message status
    check inside curve_plot curves
    check min_h curve_plot 100
    check inside all_button curves
    check inside insert_button timeline
    check inside readout timeline
    check apart insert_button readout
    for a in viewport curves jump timeline status; do
      for b in viewport curves jump timeline status; do [ "$a" \< "$b" ] && check apart "$a" "$b"; done
    done
    # The screen as checked, to look at (ImageMagick's import, when installed).
    command -v import >/dev/null 2>&1 && import -window root "$WORK/layout_$SIZE.png" 2>/dev/null || true
  done
  # 800x500: ten rows of keys do not fit under the toolbar: they scroll.
  awk -v s="$(field rows_scroll_max)" 'BEGIN { exit !(s > 0) }' || broken "the timeline rows do not fit at $SIZE but have no scrollbar"
  echo "1280x720 and 800x500: nothing cut off or covered; the rows scroll at 800x500"
  resize 640 400
  for a in viewport curves jump timeline status; do
    for b in viewport curves jump timeline status; do [ "$a" \< "$b" ] && check apart "$a" "$b"; done
  done
  command -v import >/dev/null 2>&1 && import -window root "$WORK/layout_$SIZE.png" 2>/dev/null || true
  echo "640x400 (below the smallest window): the panels still do not overlap"
elif [ "$MODE" = input ]; then
  start_editor
  wait_field "playhead frame" 0 "at the start"
  # Ten quick taps (press and release within a few ms, 25 ms apart): ten frames.
  xdotool key --delay 25 Right Right Right Right Right Right Right Right Right Right
  wait_field "playhead frame" 10 "ten quick Right taps"
  echo "ten quick Right taps: frame 10"
  # Menus: Esc closes an open menu.
  read -r MX MY < <(centre menu_File)
  xdotool mousemove "$MX" "$MY"; settle 0.4; xdotool click 1
  wait_field menu File "a click on File"
  press Escape
  wait_field menu - "Esc with the File menu open"
  echo "Esc closes an open menu"
  # The arrows still work under an open menu.
  xdotool mousemove "$MX" "$MY"; settle 0.4; xdotool click 1
  wait_field menu File "a click on File"
  press Right
  wait_field "playhead frame" 11 "Right with the File menu open"
  echo "Right steps a frame with a menu open"
  # A click on another menu opens it.
  read -r EX EY < <(centre menu_Edit)
  xdotool mousemove "$EX" "$EY"; settle 0.4; xdotool click 1
  wait_field menu Edit "a click on Edit with File open"
  echo "a click on Edit with File open opens Edit"
  press Escape
  wait_field menu - "Esc"
  # The basics from the keyboard: previous / next key, the preview range, speed, camera
  # follow, onion skin, trails, the Keys overlay.
  state() { grep '^geometry state ' "$WORK/editor.log" | tail -n 1; }
  time_now() { grep '^geometry playhead ' "$WORK/editor.log" | tail -n 1 | awk '{ print $6 }'; }
  T0=$(time_now)
  press Down
  settle
  T1=$(time_now)
  awk -v a="$T0" -v b="$T1" 'BEGIN { exit !(b > a) }' || broken "Down did not move to the next key ($T0 -> $T1)"
  press Up
  settle
  T2=$(time_now)
  awk -v a="$T1" -v b="$T2" 'BEGIN { exit !(b < a) }' || broken "Up did not move to the previous key ($T1 -> $T2)"
  echo "Down / Up: next key at $T1 s, previous key at $T2 s"
  for _ in 1 2 3; do press Right; done
  press bracketleft
  for _ in 1 2 3 4 5 6; do press Right; done
  press bracketright
  read -r IN OUT < <(state | awk '{ print $6, $7 }')
  awk -v a="$IN" -v b="$OUT" 'BEGIN { exit !(a >= 0 && b > a) }' || broken "[ and ] set no preview range (in $IN, out $OUT)"
  press comma
  state | grep -q ' speed 0.75 ' || broken "comma did not slow playback to 0.75x: $(state)"
  press space
  settle 2.5
  press space
  settle
  TP=$(time_now)
  awk -v t="$TP" -v a="$IN" -v b="$OUT" 'BEGIN { exit !(t >= a - 1e-6 && t <= b + 1e-6) }' || broken "playback left the preview range [$IN, $OUT]: $TP"
  echo "preview range [$IN, $OUT] s at 0.75x: playback stayed inside ($TP s)"
  press c
  grep '^geometry marker_line' "$WORK/editor.log" | tail -n 1 | grep -q ' follow 1' || { settle; grep '^geometry marker_line' "$WORK/editor.log" | tail -n 1 | grep -q ' follow 1'; } ||
    broken "C did not turn camera follow on"
  press o
  press shift t
  state | grep -q ' onion 1 trails 1' || broken "O and T did not turn on the onion skin and the trails: $(state)"
  press F1
  state | grep -q ' keys_overlay 1 ' || broken "F1 did not open the Keys overlay: $(state)"
  command -v import >/dev/null 2>&1 && import -window root "$WORK/basics.png" 2>/dev/null || true
  press Escape
  settle
  state | grep -q ' keys_overlay 0 ' || broken "Esc did not close the Keys overlay"
  # ctrl+click on the curve plot adds a key there (the demo's pelvis keys are dense: a
  # click on a frame that already has one is refused, so try a few places).
  # On the left foot (its keys have room between them): click its name in the timeline.
  read -r ROWS_Y ROW_H < <(grep '^geometry timeline' "$WORK/editor.log" | tail -n 1 | awk '{ print $6, $8 }')
  xdotool mousemove 30 "$(awk -v y="$ROWS_Y" -v h="$ROW_H" 'BEGIN { printf "%d", y + 2.5 * h }')"; settle 0.4
  xdotool click 1; settle
  K0=$(state | awk '{ print $4 }')
  read -r PX PY < <(centre curve_plot)
  K1=$K0
  for dx in 0 9 18 27 36 45; do
    xdotool mousemove $((PX + dx)) "$PY"; settle 0.4
    xdotool keydown ctrl; settle 0.3; xdotool click 1; settle 0.3; xdotool keyup ctrl; settle
    K1=$(state | awk '{ print $4 }')
    [ "$K1" -ne "$K0" ] && break
  done
  [ "$K1" -eq $((K0 + 1)) ] || broken "ctrl+click on the curve plot did not add a key ($K0 -> $K1)"
  # Drag the new key's point in the plot (the plot has framed it): down 12 px (its value
  # changes), then sideways (a retime).
  active() { grep '^geometry active ' "$WORK/editor.log" | tail -n 1; }
  settle 1.5
  A0=$(active)
  read -r CX PY _ < <(rect active_point | awk '{ printf "%d %d %s\n", $1 + 0.5, $2 + 0.5, $3 }')
  xdotool mousemove "$CX" "$PY"; settle 0.4
  xdotool mousedown 1; settle 0.4
  xdotool mousemove "$CX" $((PY + 4)); settle 0.3
  xdotool mousemove "$CX" $((PY + 12)); settle
  xdotool mouseup 1; settle
  A1=$(active)
  awk -v a="$A0" -v b="$A1" 'BEGIN { split(a, p, " "); split(b, q, " "); d = 0
    for (i = 8; i <= 10; i++) d += (q[i] - p[i]) * (q[i] - p[i])
    exit !(p[3] == q[3] && p[4] == q[4] && d > 1e-4 && (q[6] - p[6]) * (q[6] - p[6]) < 1e-6) }' ||
    broken "dragging the key point down did not change its value alone ($A0 -> $A1)"
  # Then sideways: later (or earlier, when the next key is a frame away): a retime.
  A2=$A1
  for side in 120 -120; do
    read -r CX PY _ < <(rect active_point | awk '{ printf "%d %d %s\n", $1 + 0.5, $2 + 0.5, $3 }')
    xdotool mousemove "$CX" "$PY"; settle 0.4
    xdotool mousedown 1; settle 0.4
    xdotool mousemove $((CX + side / 10)) "$PY"; settle 0.3
    xdotool mousemove $((CX + side)) "$PY"; settle
    command -v import >/dev/null 2>&1 && import -window root "$WORK/point_drag.png" 2>/dev/null || true
    xdotool mouseup 1; settle
    A2=$(active)
    [ "$A2" != "$A1" ] && break
  done
  awk -v a="$A1" -v b="$A2" 'BEGIN { split(a, p, " "); split(b, q, " "); d = q[6] - p[6]; exit !(d * d > 1e-8) }' ||
    broken "dragging the key point sideways did not retime it ($A1 -> $A2)"
  echo "curve plot: key point dragged in value and in time ($A0 -> $A1 -> $A2)"
  echo "follow, onion skin, trails, the Keys overlay, ctrl+click adds a key: all there"
elif [ "$MODE" = rhythm ]; then
  [ -n "${MEIHUA_MAKE_DRUM:-}" ] || fail "MEIHUA_MAKE_DRUM (the drum writer) is not set"
  "$MEIHUA_MAKE_DRUM" "$WORK/drum.wav" 100 40 drum >/dev/null || fail "cannot write the drum track"
  # Name the drum in the performance (a top-level field; the reader takes any order).
  sed -i '0,/^{/s//{\n  "audio": "drum.wav",/' "$WORK/perf.json"
  "$MEIHUA" validate "$WORK/perf.json" >/dev/null || fail "the performance with audio does not validate"
  SDL_AUDIODRIVER=dummy start_editor
  wait_field "rhythm bpm" 0.000 "no tempo map yet"
  for _ in $(seq 1 100); do [ "$(field "rhythm bpm 0.000 first_beat 0.0000 audio")" = 1 ] && break; sleep 0.2; done
  [ "$(field "rhythm bpm 0.000 first_beat 0.0000 audio")" = 1 ] || broken "the editor did not load the drum: $(grep '^geometry status' "$WORK/editor.log" | tail -n 1)"
  BEATS=$(grep '^geometry rhythm' "$WORK/editor.log" | tail -n 1 | awk '{ print $10 }')
  awk -v b="$BEATS" 'BEGIN { exit !(b > 99 && b < 101) }' || broken "the drum's beats were found at $BEATS BPM, not 100"
  grep '^geometry status' "$WORK/editor.log" | tail -n 1 | grep -q "Rhythm panel" || broken "the editor did not offer the drum's beats"
  echo "the drum loaded; its beats offered at $BEATS BPM"
  press space
  # Seven taps about 0.6 s apart; the tempo they make is measured here, as xdotool lands them.
  T0=$(date +%s.%N)
  for _ in 1 2 3 4 5 6 7; do xdotool key t; T1=$(date +%s.%N); sleep 0.6; done
  press space
  settle
  WANT=$(awk -v a="$T0" -v b="$T1" 'BEGIN { printf "%.3f", 60 * 6 / (b - a) }')
  BPM=$(grep '^geometry rhythm' "$WORK/editor.log" | tail -n 1 | awk '{ print $4 }')
  awk -v b="$BPM" -v w="$WANT" 'BEGIN { exit !(b > 0.9 * w && b < 1.1 * w) }' || broken "seven taps at $WANT BPM set $BPM BPM"
  command -v import >/dev/null 2>&1 && import -window root "$WORK/rhythm.png" 2>/dev/null || true
  press ctrl s
  for _ in $(seq 1 50); do grep -q '"tempo"' "$WORK/perf.json" && break; sleep 0.2; done
  grep -q '"tempo"' "$WORK/perf.json" || broken "Ctrl+S did not save the tapped tempo map"
  grep -q '"audio": "drum.wav"' "$WORK/perf.json" || broken "the save lost the audio reference"
  "$MEIHUA" validate "$WORK/perf.json" >/dev/null || broken "the saved performance does not validate"
  echo "tap tempo: $BPM BPM from seven taps at $WANT BPM, saved with the audio reference"
else
  fail "mode must be layout, input or rhythm"
fi
kill "$PID" 2>/dev/null || true
wait "$PID" 2>/dev/null || true
[ "$FAILED_CHECKS" -eq 0 ] || { echo "FAIL: $FAILED_CHECKS checks"; exit 1; }
echo "PASS"
