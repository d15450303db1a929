#!/usr/bin/env bash
# `render` states the memory a size needs and refuses, before any work, what the machine
# cannot hold: under an address-space limit of 1 GB each case below is one line on stderr
# naming the size and the memory it needs (the estimate in src/app/render_checks.h,
# docs/hardening.md), exit 2, and no --out folder created.
# Usage: hostile_render_memory.sh MEIHUA SCRATCH_DIR
set -uo pipefail
meihua=$1 dir=$2
rm -rf "$dir"; mkdir -p "$dir"
fail() { echo "hostile_render_memory: $*" >&2; exit 1; }
n=0
while IFS='|' read -r args want; do
  [ -z "$args" ] && continue
  n=$((n + 1))
  out="$dir/out$n"
  # shellcheck disable=SC2086
  err=$( (ulimit -v 1000000; exec "$meihua" render --out "$out" $args) 2>&1 >/dev/null ); rc=$?
  lines=$(printf '%s\n' "$err" | wc -l)
  echo "render $args: exit $rc: $err"
  [ "$rc" -eq 2 ] || fail "render $args: exit $rc, want 2"
  [ "$lines" -eq 1 ] || fail "render $args: $lines lines on stderr, want 1"
  case "$err" in
    "meihua: render: --size $want of memory; this machine has "*" GB available (choose a smaller --size)") ;;
    *) fail "render $args: want 'meihua: render: --size $want of memory; this machine has N GB available ...'" ;;
  esac
  [ ! -e "$out" ] || fail "render $args: the refused render created $out"
done <<'CASES'
--size 8192x8192 --frames 0:0|8192x8192 needs about 1.8 GB
--size 4096x4096 --frames 0:0 --quality final|4096x4096 at --quality final needs about 1.1 GB
--size 4096x4096 --frames 0:7|4096x4096 needs about 1.1 GB
--size 8192x8192 --frames 0:0 --quality final|8192x8192 at --quality final needs about 3.7 GB
--size 16384x16384|16384x16384 needs about 15.2 GB
--size 16384x16384 --frames 0:0 --quality final|16384x16384 at --quality final needs about 14.2 GB
CASES
echo "hostile_render_memory: $n sizes refused with the memory they need"
