#!/usr/bin/env bash
# Window test of directing a routine from nothing, as a new user does it: under Xvfb,
# real mouse and keyboard input through xdotool starts a new empty stage (File > New
# stage > empty), places eight poles by clicking the floor in the viewport's stage mode,
# plans a route from the first pole to the last (Plan route..., click the goal pole for
# each foot, Accept), adds a gesture and a jump by hand (the jump's target poles picked
# by clicking a pole), plays it, saves it (ctrl+S, Enter in the Save as dialog), opens it
# again (File > Open..., Enter) and quits (ctrl+Q). Then the saved file must validate and
# hold the eight poles where they were clicked, the route and the two items, and open
# again. The editor prints where everything is (--print-geometry: the widgets' rects, the
# viewport's view-projection, each pole top's pixel, its state), so the clicks are
# computed, and every step waits for the state it expects instead of sleeping.
#
#   direct_window_test.sh MEIHUA SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail, 77 skipped (no xvfb-run / xdotool).
set -euo pipefail
MEIHUA=$1
SRC=$2
WORK=$3
CHECK="$SRC/tests/ui/direct_window_check.cmake"
CMAKE=${CMAKE_COMMAND:-cmake}

# shellcheck source=tests/ui/window_test_common.sh
. "$(dirname "$0")/window_test_common.sh"
run_under_xvfb "$WORK" "$0" "$@"

LOG="$WORK/editor.log"
PID=
fail() {
  echo "FAIL: $*"
  [ -f "$LOG" ] && grep -E '^geometry (status|direct state)' "$LOG" | tail -n 4
  command -v import >/dev/null 2>&1 && import -window root "$WORK/failure.png" 2>/dev/null && echo "screen: $WORK/failure.png"
  [ -n "$PID" ] && kill "$PID" 2>/dev/null
  exit 1
}
settle() { sleep "${1:-0.4}"; }
# Waits until the last state line satisfies the awk condition $1 (fields by name: the
# state line is "name value" pairs), up to $2 seconds (default 60).
state_ok() {
  last "direct state" | awk -v cond="$1" '
    { for (i = 4; i < NF; i += 2) v[$i] = $(i + 1) }
    END {
      # cond: "name op value" terms joined by &&
      n = split(cond, terms, / *&& */)
      for (t = 1; t <= n; t++) {
        split(terms[t], p, " ")
        a = v[p[1]] + 0; b = p[3] + 0
        if (p[2] == "==" && !(a == b)) exit 1
        if (p[2] == "!=" && !(a != b)) exit 1
        if (p[2] == ">" && !(a > b)) exit 1
        if (p[2] == ">=" && !(a >= b)) exit 1
        if (p[2] == "<" && !(a < b)) exit 1
      }
      exit 0
    }'
}
wait_state() {
  local limit=$(( ${2:-60} * 5 ))
  for _ in $(seq 1 "$limit"); do
    state_ok "$1" && return 0
    kill -0 "$PID" 2>/dev/null || fail "the editor exited while waiting for: $1"
    sleep 0.2
  done
  fail "timed out waiting for: $1"
}
state_field() { last "direct state" | awk -v k="$1" '{ for (i = 4; i < NF; i += 2) if ($i == k) print $(i + 1) }'; }
# The pixel of floor point (x, 0, z) (or (x, y, z) with a third argument) from the
# viewport's view-projection.
floor_px() {
  last "direct viewport" | awk -v x="$1" -v z="$2" -v y="${3:-0}" '{
    ox = $4; oy = $5; w = $6; h = $7
    for (i = 0; i < 16; i++) m[i] = $(9 + i)
    cx = m[0] * x + m[4] * y + m[8] * z + m[12]
    cy = m[1] * x + m[5] * y + m[9] * z + m[13]
    cw = m[3] * x + m[7] * y + m[11] * z + m[15]
    px = ox + (cx / cw * 0.5 + 0.5) * w
    py = oy + (cy / cw * 0.5 + 0.5) * h
    if (cw <= 0 || px < ox + 4 || py < oy + 40 || px > ox + w - 4 || py > oy + h - 24) { print "off"; exit }
    printf "%d %d\n", int(px + 0.5), int(py + 0.5)
  }'
}
pole_px() {
  local line
  line=$(last "direct pole $1 ")
  [ -n "$line" ] || fail "pole $1 is not on screen"
  echo "$line" | awk '{ printf "%d %d\n", int($5 + 0.5), int($6 + 0.5) }'
}

cd "$WORK"
"$MEIHUA" edit --print-geometry --no-recover > "$LOG" 2>&1 &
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

# 1. File > New stage > empty: stage mode on, no poles.
click menu_File
read -r NX NY < <(rect_centre menu_new_stage)
xdotool mousemove "$NX" "$NY"; settle
read -r EX EY < <(rect_centre menu_new_empty)
xdotool mousemove $((NX + 40)) "$NY"; settle 0.2
xdotool mousemove "$EX" "$EY"; settle 0.3
click_at "$EX" "$EY"
wait_state "poles == 0 && routine == 0 && stage_mode == 1"
echo "new empty stage, stage mode on"
settle 1

# 2. Eight poles, clicked on the floor 0.8 m apart along +X, every other one 0.25 m back.
XS=(-2.8 -2.0 -1.2 -0.4 0.4 1.2 2.0 2.8)
ZS=(0 0.25 0 0.25 0 0.25 0 0.25)
for i in $(seq 0 7); do
  P=$(floor_px "${XS[$i]}" "${ZS[$i]}")
  [ "$P" != off ] || fail "floor point (${XS[$i]}, ${ZS[$i]}) is not in the viewport"
  read -r PX PY <<< "$P"
  click_at "$PX" "$PY"
  wait_state "poles == $((i + 1))" 30
done
echo "eight poles placed"
wait_state "poles == 8 && routine == 0 && problem == -1"

# 2b. Drag pole 3 by its top 0.3 m back (-Z), then undo the move (ctrl+Z).
pole_at() { last "direct pole $1 " | awk '{ print $8, $9 }'; }
read -r P3X P3Z < <(pole_at 3)
read -r AX AY < <(pole_px 3)
P=$(floor_px "$P3X" "$(awk -v z="$P3Z" 'BEGIN { print z - 0.3 }')" 1.5)
[ "$P" != off ] || fail "the place to drag pole 3 to is not in the viewport"
read -r BX BY <<< "$P"
xdotool mousemove "$AX" "$AY"; settle 0.3
xdotool mousedown 1; settle 0.3
xdotool mousemove $(( (AX + BX) / 2 )) $(( (AY + BY) / 2 )); settle 0.3
xdotool mousemove "$BX" "$BY"; settle 0.6
xdotool mouseup 1; settle
for _ in $(seq 1 100); do
  read -r NX3 NZ3 < <(pole_at 3)
  awk -v a="$NZ3" -v b="$P3Z" 'BEGIN { d = b - a - 0.3; exit (d * d < 0.03 * 0.03) ? 0 : 1 }' && break
  sleep 0.2
done
awk -v a="$NZ3" -v b="$P3Z" -v xa="$NX3" -v xb="$P3X" 'BEGIN { d = b - a - 0.3; e = xa - xb; exit (d * d < 0.03 * 0.03 && e * e < 0.03 * 0.03) ? 0 : 1 }' ||
  fail "pole 3 did not follow the drag: at ($NX3, $NZ3), from ($P3X, $P3Z)"
echo "dragged pole 3 from z $P3Z to $NZ3"
press ctrl+z
for _ in $(seq 1 100); do
  read -r NX3 NZ3 < <(pole_at 3)
  [ "$NZ3" = "$P3Z" ] && [ "$NX3" = "$P3X" ] && break
  sleep 0.2
done
[ "$NZ3" = "$P3Z" ] && [ "$NX3" = "$P3X" ] || fail "undo did not put pole 3 back: at ($NX3, $NZ3)"
wait_state "poles == 8"
echo "undone: pole 3 back at ($NX3, $NZ3)"

# 2c. A ninth pole, deleted again with Delete over the viewport; a pole whose disc would
#     overlap pole 0's is refused with a message.
read -r PX PY < <(floor_px 0.0 -1.0)
click_at "$PX" "$PY"
wait_state "poles == 9 && selected_pole == 8"
press Delete
wait_state "poles == 8"
echo "added pole 8 and deleted it"
read -r PX PY < <(floor_px -2.55 0)
click_at "$PX" "$PY"
for _ in $(seq 1 50); do last status | grep -q "would overlap pole 0" && break; sleep 0.2; done
last status | grep -q "would overlap pole 0" || fail "an overlapping pole was not refused"
state_ok "poles == 8" || fail "an overlapping pole was added"
echo "an overlapping pole is refused"

# 3. Plan route... : click the last pole for the left foot and again for the right.
click plan_route
wait_state "pick == 2"
settle 0.5
read -r GX GY < <(pole_px 7)
click_at "$GX" "$GY"
wait_state "pick_left == 7"
wait_state "plan == 1"
click_at "$GX" "$GY"
wait_state "pick == 0 && plan == 1"
# The plan on show over the pole tops (kept for a look: plan.png).
command -v import >/dev/null 2>&1 && import -window root "$WORK/plan.png" 2>/dev/null || true
MOVES=$(state_field moves)
echo "planned $MOVES moves to pole 7"
[ "$MOVES" -gt 0 ] || fail "the plan has no moves"
click accept_plan
wait_state "routine == $MOVES && plan == 0 && problem == -1"
echo "accepted: $MOVES routine items"

# 4. A gesture and a jump by hand; the jump lands on pole 6 (picked in the viewport).
click add_gesture
wait_state "routine == $((MOVES + 1))"
click add_jump
wait_state "routine == $((MOVES + 2)) && items == $((MOVES + 1))"
click pick_poles
wait_state "pick == 1"
read -r GX GY < <(pole_px 6)
click_at "$GX" "$GY"
wait_state "pick_left == 6"
click_at "$GX" "$GY"
wait_state "pick == 0 && problem == -1"
echo "gesture and jump added"
command -v import >/dev/null 2>&1 && import -window root "$WORK/routine.png" 2>/dev/null || true
grep -q "^geometry status.*cannot be generated" <(last "status") && fail "the routine does not generate"

# 5. Play: space starts it, the playhead runs, space stops it.
read -r VX VY < <(floor_px 0 -1.5)
xdotool mousemove "$VX" "$VY"; settle
press space
wait_state "playing == 1"
wait_state "playhead > 0.5" 60
press space
wait_state "playing == 0"
echo "played to $(state_field playhead) s of $(state_field duration) s"

# 6. Save: ctrl+S asks for a name (performance.json, in the working folder); Enter saves.
press ctrl+s
settle 1
press Return
for _ in $(seq 1 100); do
  [ "$(state_field path)" != "-" ] && state_ok "dirty == 0" && break
  sleep 0.2
done
[ -f "$WORK/performance.json" ] || fail "nothing was saved"
state_ok "dirty == 0" || fail "the document is still dirty after saving"
cp "$WORK/performance.json" "$WORK/saved.json"
echo "saved $(state_field path)"

# 7. File > Open... : the dialog offers the file; Enter opens it again.
click menu_File
click menu_open
settle 1
press Return
for _ in $(seq 1 100); do
  last status | grep -q "opened performance.json" && break
  sleep 0.2
done
last status | grep -q "opened performance.json" || fail "the file was not opened again"
wait_state "poles == 8 && routine == $((MOVES + 2)) && problem == -1 && dirty == 0"
echo "opened it again"

# 8. Quit.
press ctrl+q
for _ in $(seq 1 100); do
  kill -0 $PID 2>/dev/null || break
  sleep 0.2
done
kill -0 $PID 2>/dev/null && fail "the editor did not quit"
wait $PID || fail "the editor exited with an error"
PID=

# The saved file: valid, eight poles where they were clicked, the route, the gesture and
# the jump onto pole 6; and it opens in the editor again.
"$MEIHUA" validate "$WORK/saved.json" || fail "the saved file does not validate"
"$CMAKE" -DFILE="$WORK/saved.json" -P "$CHECK" > "$WORK/saved.txt" 2>&1 || fail "cannot read the saved file"
cat "$WORK/saved.txt"
grep -qx "poles 8" "$WORK/saved.txt" || fail "the saved stage does not have 8 poles"
for i in $(seq 0 7); do
  awk -v id="$i" -v x="${XS[$i]}" -v z="${ZS[$i]}" '
    $1 == "pole" && $2 == id { found = 1; dx = $3 - x; dz = $4 - z; if (dx * dx + dz * dz > 0.05 * 0.05) exit 1 }
    END { exit found ? 0 : 1 }' "$WORK/saved.txt" || fail "pole $i is not where it was clicked (${XS[$i]}, ${ZS[$i]})"
done
grep -qx "start 0 0" "$WORK/saved.txt" || fail "the performer does not start on the first pole"
[ "$(grep -c '^item ' "$WORK/saved.txt")" -eq $((MOVES + 2)) ] || fail "the saved routine does not have $((MOVES + 2)) items"
grep -q "^item $((MOVES - 1)) [a-z]* [A-Za-z0-9]* 7 7$" "$WORK/saved.txt" || fail "the route does not end on pole 7"
grep -q "^item $MOVES gesture HA2 " "$WORK/saved.txt" || fail "no gesture after the route"
grep -q "^item $((MOVES + 1)) jump standing 6 6$" "$WORK/saved.txt" || fail "no jump onto pole 6 at the end"
awk '$1 == "keys" && $2 > 8 { ok = 1 } END { exit ok ? 0 : 1 }' "$WORK/saved.txt" || fail "the saved file has no generated keys"
"$MEIHUA" edit "$WORK/saved.json" --no-recover --screenshot "$WORK/reopened.png" --after-frames 3 || fail "the saved file does not open in the editor"
test -s "$WORK/reopened.png" || fail "no screenshot of the reopened file"
echo "PASS: new stage, 8 poles, a $MOVES-move route, a gesture and a jump; played, saved, opened again"
