#!/usr/bin/env bash
# Messages that must say what is true, with the exit code for bad input (2): a truncated
# OGG is not reported as hours of audio; a tempo given with --fit-to-drum and a drum is
# refused, not ignored; "-0" is printed as 0; a too-long performance from `rhythm` and an
# export range a format cannot hold are bad input.
# Usage: hostile_messages.sh MEIHUA MAKE_DRUM SCRATCH_DIR
set -uo pipefail
meihua=$1 make_drum=$2 dir=$3
rm -rf "$dir"; mkdir -p "$dir"; cd "$dir"
fail() { echo "FAIL: $*"; exit 1; }
# CODE REGEX CMD...: exit CODE, exactly one stderr line, matching REGEX (grep -E).
expect() {
  local code=$1 re=$2; shift 2
  local err rc
  err=$(timeout 120 "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq "$code" ] || fail "$* exited $rc (want $code): $err"
  [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] || fail "$*: not one line: $err"
  grep -qE -- "$re" <<<"$err" || fail "$*: '$err' does not match '$re'"
  echo "ok: $* -> $err"
}

"$make_drum" drum.ogg 100 20 drum || fail "cannot make the drum"
head -c 20000 drum.ogg > cut.ogg
expect 2 "cut\.ogg: cannot tell its length: the file is truncated or damaged$" "$meihua" beats cut.ogg
"$make_drum" drum.wav 100 20 drum || fail "cannot make the drum"
expect 2 "^meihua: rhythm: --bpm and --fit-to-drum with a drum do not go together" \
  "$meihua" rhythm --audio drum.wav --fit-to-drum --bpm 90 --write never.json
expect 2 "^meihua: rhythm: --offset and --fit-to-drum with a drum do not go together" \
  "$meihua" rhythm --audio drum.wav --fit-to-drum --offset 0.2 --write never.json
[ ! -e never.json ] || fail "a refused rhythm wrote its file"

out=$("$meihua" rhythm --exaggerate -0 --write zero.json) || fail "rhythm --exaggerate -0 failed"
grep -q "exaggeration 0$" <<<"$(head -n 1 <<<"$out")" || fail "--exaggerate -0 printed as: $out"
grep -q -- "-0" <<<"$out" && fail "a -0 was printed: $out"
echo "ok: --exaggerate -0 is printed as 0"

# The longest performance a file may hold is 24 h: a tempo of 20 BPM stretches a long
# routine past it, which is bad input (exit 2), never a failed write.
"$meihua" demo --write long.json --min-keys 115000 >/dev/null || fail "cannot write the long performance"
expect 2 "^meihua: rhythm: not saving slow\.json: the result is not a valid performance: /tracks/[a-z_]+/[0-9]+/t: time [0-9.]+ s is past the longest performance a file may hold" \
  "$meihua" rhythm long.json --bpm 20 --write slow.json
[ ! -e slow.json ] || fail "the refused performance was written"
# sample --fps streams, but what it prints is capped: four hours at 1000 fps is refused.
expect 2 "^meihua: sample: --fps 1000 gives [0-9]+ frames \(about [0-9]+ GB of JSON\); at most 5000000 are printed \(lower --fps\)$" \
  "$meihua" sample long.json --fps 1000 --json
echo "messages ok"
