# Sourced by the editor's window test scripts (tests/ui/*_window_*.sh): the Xvfb start-up,
# the input pacing and the widget lookup they share. The helpers below that read the
# editor's --print-geometry output expect the caller to set LOG (that output) and to
# define fail().
#
#   run_under_xvfb WORK_DIR "$0" "$@"
# Outside Xvfb: skips the test (exit 77; under CI=true fails) when xvfb-run or xdotool is
# missing, makes a fresh WORK_DIR and a private XDG_RUNTIME_DIR, and runs the calling script again inside
# a 1280x720 Xvfb (it does not return). Inside (MEIHUA_XVFB_INNER=1): returns at once.
# GLIBC_TUNABLES comes from MEIHUA_XVFB_TUNABLES (set by tests/cli/edit.cmake and ./run):
# it keeps Xvfb's frame-sized malloc buffers, without which Xvfb spends ~25 ms of CPU
# faulting in each 1280x720 frame. Auto-repeat starts after 10 s (-ardelay): a key that
# press() holds must not repeat when a loaded machine is slow to send its release (a
# repeated ctrl+Z undoes twice); no test relies on auto-repeat.

# Skips the test (exit 77) with REASON, except under CI=true, where what a test needs
# missing is a failure (exit 1): a CI run must not go green without its window tests.
skip_or_fail() {
  if [ "${CI:-}" = true ]; then echo "FAIL: $1 (CI=true: window tests must run)"; exit 1; fi
  echo "skip: $1"; exit 77
}

run_under_xvfb() {
  [ "${MEIHUA_XVFB_INNER:-}" = 1 ] && return 0
  local work=$1 tool
  shift
  for tool in xvfb-run xdotool; do
    command -v "$tool" >/dev/null 2>&1 || skip_or_fail "$tool is not installed (./run deps)"
  done
  rm -rf "$work" && mkdir -p "$work"
  export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$work/xdg-runtime}
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
  exec env MEIHUA_XVFB_INNER=1 GLIBC_TUNABLES="${MEIHUA_XVFB_TUNABLES:-}" \
    xvfb-run -a -s "-screen 0 1280x720x24 -ardelay 10000" bash "$@"
}

# Lets a few frames pass (lavapipe frames are slow on a loaded machine); default 0.8 s.
settle() { sleep "${1:-0.8}"; }

# Presses the keys together, holds them PRESS_HOLD seconds (default 0.5), releases them
# in reverse order. Held for a while: ImGui 1.86 reads the key state once a frame, so a
# press and release between two frames would be lost (a user's press lasts longer anyway).
press() {
  local k
  for k in "$@"; do xdotool keydown "$k"; done
  settle "${PRESS_HOLD:-0.5}"
  for ((k = $#; k > 0; k--)); do xdotool keyup "${!k}"; done
  settle
}

# The last line of the editor's output that starts with "geometry $1".
last() { grep "^geometry $1" "$LOG" | tail -n 1 || true; }

# The centre of a rect printed as "geometry direct rect NAME ..." or "geometry rect NAME ...",
# waiting for it to show.
rect_centre() {
  local line=""
  for _ in $(seq 1 150); do
    line=$(grep -E "^geometry (direct )?rect $1 " "$LOG" | tail -n 1 || true)
    [ -n "$line" ] && break
    sleep 0.2
  done
  [ -n "$line" ] || fail "no widget '$1' on screen"
  echo "$line" | awk '{ n = NF; printf "%d %d\n", int(($(n-3) + $(n-1)) / 2 + 0.5), int(($(n-2) + $n) / 2 + 0.5) }'
}

# A left click at pixel ($1, $2), and on the centre of the widget named $1.
click_at() {
  xdotool mousemove "$1" "$2"; settle 0.3
  xdotool mousedown 1; settle 0.25
  xdotool mouseup 1; settle
}
click() {
  local x y
  read -r x y < <(rect_centre "$1")
  click_at "$x" "$y"
}
