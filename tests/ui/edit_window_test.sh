#!/usr/bin/env bash
# Window test of `meihua edit`, as a user would use it: under Xvfb, real mouse and
# keyboard input through xdotool drags a pelvis key two-and-a-bit frames later, drags
# its Bezier handle with shift (axis lock), scrubs the ruler and inserts a key there
# (I), saves (ctrl+S) and quits (ctrl+Q); then the saved file must differ from the
# original by exactly those three edits. The editor prints where things are on screen
# (--print-geometry), so nothing here depends on guessed pixel positions.
#
#   edit_window_test.sh MEIHUA SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail, 77 skipped (no xvfb-run / xdotool).
set -euo pipefail
MEIHUA=$1
SRC=$2
WORK=$3
CHECK="$SRC/tests/ui/edit_window_check.cmake"
CMAKE=${CMAKE_COMMAND:-cmake}

# shellcheck source=tests/ui/window_test_common.sh
. "$(dirname "$0")/window_test_common.sh"
run_under_xvfb "$WORK" "$0" "$@"
PRESS_HOLD=0.6

fail() {
  echo "FAIL: $*"
  [ -f "$WORK/editor.log" ] && tail -n 12 "$WORK/editor.log"
  command -v import >/dev/null 2>&1 && import -window root "$WORK/failure.png" 2>/dev/null && echo "screen: $WORK/failure.png"
  exit 1
}

# The document: the demo as a file (or the small fixture when the demo cannot be written).
if ! "$MEIHUA" demo --write "$WORK/perf.json" >/dev/null 2>&1; then
  cp "$SRC/tests/data/perf_small.json" "$WORK/perf.json"
  echo "note: meihua demo --write failed; using tests/data/perf_small.json"
fi
cp "$WORK/perf.json" "$WORK/orig.json"

dump() { "$CMAKE" -DMODE=dump -DFILE="$1" -P "$CHECK" 2>&1; }
dump "$WORK/orig.json" > "$WORK/orig.dump" || fail "cannot read the original file"

# A pelvis key k with an eased segment after it and room around it: at least 5 frames
# to its neighbours and 8 frames between keys k+1 and k+2 (where the new key goes).
read -r K TK TNEXT TNEXT2 X1 Y1 X2 Y2 FPS < <(awk '
  /^fps/ { fps = $2 }
  /^pelvis/ { n++; t[$2] = $3; interp[$2] = $4; x1[$2] = $5; y1[$2] = $6; x2[$2] = $7; y2[$2] = $8 }
  /^jump/ { for (i = 3; i <= 6; i++) span[$i] = 1 }
  END {
    f = 1.0 / fps
    best = -1
    for (k = 1; k + 2 < n; k++) {
      if (interp[k] != "bezier") continue
      if (t[k] - t[k-1] < 5 * f || t[k+1] - t[k] < 5 * f || t[k+2] - t[k+1] < 8 * f) continue
      if (t[k+2] - t[k] > 1.2) continue  # both must fit the zoomed-in view
      if (best < 0) best = k
      if (!(t[k] in span)) { best = k; break }   # a key that no jump span ends on
    }
    if (best < 0) { print "none"; exit }
    k = best
    printf "%d %.9f %.9f %.9f %s %s %s %s %s\n", k, t[k], t[k+1], t[k+2], x1[k], y1[k], x2[k], y2[k], fps
  }' "$WORK/orig.dump")
[ "$K" != none ] || fail "no pelvis key with room to drag in the document"
echo "pelvis key $K at $TK s (next $TNEXT, $TNEXT2), ease $X1 $Y1 $X2 $Y2, $FPS fps"

"$MEIHUA" edit "$WORK/perf.json" --print-geometry --no-recover > "$WORK/editor.log" 2>&1 &
PID=$!
for _ in $(seq 1 300); do
  grep -q '^geometry end' "$WORK/editor.log" 2>/dev/null && break
  kill -0 $PID 2>/dev/null || fail "the editor exited early"
  sleep 0.2
done
grep -q '^geometry end' "$WORK/editor.log" || fail "the editor never drew a frame"
settle 1.5
read -r KEYS_X ROWS_Y ROW_H RULER_Y RULER_H START PPS < <(grep '^geometry timeline' "$WORK/editor.log" | tail -n 1 |
  awk '{ print $4, $6, $8, $10, $12, $14, $16 }')
echo "timeline: keys at x $KEYS_X, rows at y $ROWS_Y, start $START s, $PPS px/s"
# No window manager under Xvfb: give the editor the keyboard focus directly.
WID=$(xdotool search --sync --onlyvisible --name "meihua edit" | head -n 1)
[ -n "$WID" ] || fail "cannot find the editor window"
xdotool windowfocus --sync "$WID" || true

# 1. Zoom in with the mouse wheel over key K (the time under the mouse stays put) until
#    a frame is several pixels wide, then drag key K by DX pixels (2.4 frames).
geometry() {
  read -r KEYS_X ROWS_Y ROW_H RULER_Y RULER_H START PPS < <(grep '^geometry timeline' "$WORK/editor.log" | tail -n 1 |
    awk '{ print $4, $6, $8, $10, $12, $14, $16 }')
}
key_xy() {
  read -r KX KY < <(awk -v kx="$KEYS_X" -v ry="$ROWS_Y" -v rh="$ROW_H" -v s="$START" -v pps="$PPS" -v t="$1" \
    'BEGIN { printf "%d %d\n", int(kx + (t - s) * pps + 0.5), int(ry + 1.5 * rh + 0.5) }')
}
key_xy "$TK"
NOTCHES=$(awk -v pps="$PPS" 'BEGIN { n = 0; while (pps < 380) { pps *= 1.2; n++ } print n }')
if [ "$NOTCHES" -gt 0 ]; then
  xdotool mousemove "$KX" "$KY"; settle
  for _ in $(seq 1 "$NOTCHES"); do xdotool click 4; sleep 0.1; done
  settle 2
  geometry
  echo "zoomed in $NOTCHES wheel notches: start $START s, $PPS px/s"
fi
key_xy "$TK"
DX=$(awk -v pps="$PPS" -v fps="$FPS" 'BEGIN { printf "%d", int(2.4 * pps / fps + 0.5) }')
[ "$DX" -ge 4 ] || fail "the timeline is zoomed out too far to drag a few frames ($DX px)"
xdotool mousemove "$KX" "$KY"; settle
xdotool mousedown 1; settle
xdotool mousemove $((KX + 2)) "$KY"; settle 0.3
xdotool mousemove $((KX + DX)) "$KY"; settle
xdotool mouseup 1; settle
# The new time: the dragged offset, the key snapped to a whole frame.
T_DRAG=$(awk -v t="$TK" -v dx="$DX" -v pps="$PPS" -v fps="$FPS" 'BEGIN { f = (t + dx / pps) * fps; printf "%.9f", int(f + 0.5) / fps }')
echo "dragged key $K by $DX px: expect t = $T_DRAG"

# 2. Drag the key's first Bezier handle right with shift held (axis lock: x only).
HLINE=""
for _ in $(seq 1 50); do
  HLINE=$(grep "^geometry handle track 0 key $K handle 1 " "$WORK/editor.log" | tail -n 1 || true)
  [ -n "$HLINE" ] && break
  sleep 0.2
done
[ -n "$HLINE" ] || fail "the curve editor shows no handle for pelvis key $K"
settle
HLINE=$(grep "^geometry handle track 0 key $K handle 1 " "$WORK/editor.log" | tail -n 1)
read -r HX HY UX UY < <(echo "$HLINE" | awk '{ printf "%d %d %s %s\n", int($10 + 0.5), int($12 + 0.5), $14, $16 }')
HDX=12
HDY=$(awk -v ux="$UX" -v uy="$UY" -v dx=$HDX 'BEGIN { a = uy < 0 ? -uy : uy; print (a * 2 < ux * dx * 0.5) ? 2 : 0 }')
X1_NEW=$(awk -v x1="$X1" -v ux="$UX" -v dx=$HDX 'BEGIN { v = x1 + ux * dx; if (v > 1) v = 1; if (v < 0) v = 0; printf "%.6f", v }')
echo "handle at ($HX, $HY), $UX per px: drag $HDX px right ($HDY px down, locked): expect x1 = $X1_NEW, y1 = $Y1"
xdotool mousemove "$HX" "$HY"; settle
xdotool keydown shift; settle 0.3
xdotool mousedown 1; settle
xdotool mousemove $((HX + 3)) "$HY"; settle 0.3
xdotool mousemove $((HX + HDX)) $((HY + HDY)); settle
xdotool mouseup 1; settle 0.3
xdotool keyup shift; settle

# 3. Scrub the ruler to a frame between keys K+1 and K+2, then insert a key there (I).
read -r RX RY T_INS < <(awk -v kx="$KEYS_X" -v ry="$RULER_Y" -v rh="$RULER_H" -v s="$START" -v pps="$PPS" -v a="$TNEXT" -v b="$TNEXT2" -v fps="$FPS" \
  'BEGIN { f = int((a + b) / 2 * fps + 0.5); x = int(kx + (f / fps - s) * pps + 0.5);
           g = int((s + (x - kx) / pps) * fps + 0.5); printf "%d %d %.9f\n", x, int(ry + rh / 2), g / fps }')
echo "scrub to x $RX: expect a new pelvis key at t = $T_INS"
xdotool mousemove "$RX" "$RY"; settle
xdotool mousedown 1; settle
xdotool mouseup 1; settle
press i

# 4. Closing with unsaved edits asks first: ctrl+Q opens the modal and the editor keeps
#    running; Esc cancels. Then a resize (the swapchain is recreated), back to 1280x720.
press ctrl q
settle 1.5
kill -0 $PID 2>/dev/null || fail "ctrl+Q closed the editor with unsaved edits without asking"
press Escape
xdotool windowsize "$WID" 1100 640; settle 2
xdotool windowsize "$WID" 1280 720; settle 2
kill -0 $PID 2>/dev/null || fail "the editor died when the window was resized"

# 5. Save and quit.
press ctrl s
for _ in $(seq 1 100); do
  cmp -s "$WORK/perf.json" "$WORK/orig.json" || break
  sleep 0.2
done
cmp -s "$WORK/perf.json" "$WORK/orig.json" && fail "ctrl+S did not change the file"
settle
press ctrl q
for _ in $(seq 1 150); do
  kill -0 $PID 2>/dev/null || break
  sleep 0.2
done
if kill -0 $PID 2>/dev/null; then kill $PID; fail "ctrl+Q did not close the editor (unsaved changes?)"; fi
set +e
wait $PID
RC=$?
set -e
[ $RC -eq 0 ] || fail "the editor exited with $RC"
[ -f "$WORK/perf.json.autosave" ] && fail "the autosave file is left behind after saving"

# 6. Exactly the three edits, nothing else.
"$CMAKE" -DMODE=same -DORIG="$WORK/orig.json" -DSAVED="$WORK/perf.json" -P "$CHECK" || fail "more than the pelvis track changed"
dump "$WORK/perf.json" > "$WORK/saved.dump" || fail "cannot read the saved file"
awk -v k="$K" -v tdrag="$T_DRAG" -v tins="$T_INS" -v x1new="$X1_NEW" '
  function abs(v) { return v < 0 ? -v : v }
  function same_ease(a, b,   p, q, i) {
    split(a, p, " "); split(b, q, " ")
    for (i = 1; i <= 4; i++) if (abs(p[i] - q[i]) > 1e-6) return 0
    return 1
  }
  FNR == NR && /^pelvis/ { n0++; t0[$2] = $3; e0[$2] = $5 " " $6 " " $7 " " $8; p0[$2] = $9; next }
  FNR == NR && /^jump/ { j0[$2] = $3 " " $4 " " $5 " " $6; next }
  /^jump/ { j1[$2] = $3 " " $4 " " $5 " " $6 }
  /^pelvis/ { n1++; t1[$2] = $3; x1[$2] = $5; y1[$2] = $6; e1[$2] = $5 " " $6 " " $7 " " $8; p1[$2] = $9 }
  END {
    bad = 0
    if (n1 != n0 + 1) { print "expected " n0 + 1 " pelvis keys, found " n1; bad = 1 }
    j = 0
    for (i = 0; i < n1; i++) {
      if (abs(t1[i] - tins) < 1e-6 && p1[i] == "manual") { inserted = 1; continue }
      want = (j == k) ? tdrag : t0[j]
      if (abs(t1[i] - want) > 1e-6) { printf "pelvis key %d: t %s, expected %s\n", j, t1[i], want; bad = 1 }
      if (j == k) {
        if (abs(x1[i] - x1new) > 2e-4) { printf "key %d ease x1 %s, expected %s\n", k, x1[i], x1new; bad = 1 }
        split(e0[j], o, " ")
        if (abs(y1[i] - o[2]) > 1e-6) { printf "key %d ease y1 %s changed (shift should lock the axis)\n", k, y1[i]; bad = 1 }
        split(e1[i], s, " ")
        if (abs(s[3] - o[3]) > 1e-6 || abs(s[4] - o[4]) > 1e-6) { printf "key %d: the second handle moved\n", k; bad = 1 }
      } else if (!same_ease(e1[i], e0[j])) { printf "pelvis key %d: ease changed\n", j; bad = 1 }
      j++
    }
    if (!inserted) { print "no manual pelvis key at " tins; bad = 1 }
    # Jump span times stay, except one that sat on the dragged key: it moves with it.
    for (j in j0) {
      split(j0[j], a, " "); split(j1[j], b, " ")
      for (f = 1; f <= 4; f++) {
        want = abs(a[f] - t0[k]) < 1e-6 ? tdrag : a[f]
        if (abs(b[f] - want) > 1e-6) { printf "jump %d time %d: %s, expected %s\n", j, f, b[f], want; bad = 1 }
      }
    }
    if (!bad) print "saved file: key " k " retimed to " tdrag ", ease x1 " x1new ", new key at " tins ", nothing else changed"
    exit bad
  }' "$WORK/orig.dump" "$WORK/saved.dump" || fail "the saved file is not what the edits should give"
echo "PASS"
