#!/usr/bin/env bash
# The hostile corpus: runs `meihua validate` on every file of tests/data/hostile/MANIFEST
# (from that folder, so messages start with the bare file name) and checks its exit code
# and its exact first line (stdout "ok" for exit 0, else the first line of stderr). Lines
# naming @CASE are files made here at run time (a FIFO, a folder, a device, a file over
# the size limit, ...), where the message starts with their path in SCRATCH.
# Usage: hostile_corpus.sh MEIHUA HOSTILE_DIR SCRATCH_DIR
set -uo pipefail
meihua=$1 dir=$2 scratch=$3
rm -rf "$scratch"; mkdir -p "$scratch"
failures=0 count=0

# @CASE -> the path to validate (made here).
make_case() {
  case "$1" in
    @fifo) mkfifo "$scratch/fifo.json"; echo "$scratch/fifo.json" ;;
    @dir) mkdir -p "$scratch/folder.json"; echo "$scratch/folder.json" ;;
    @devnull) echo /dev/null ;;
    @missing) echo "$scratch/missing.json" ;;
    @empty_name) echo "" ;;
    @over_64mib) truncate -s 67108865 "$scratch/big.json"; echo "$scratch/big.json" ;;
    @link_to_fifo) mkfifo "$scratch/fifo2"; ln -s fifo2 "$scratch/link.json"; echo "$scratch/link.json" ;;
    @unreadable) printf '{}' > "$scratch/locked.json"; chmod 000 "$scratch/locked.json"; echo "$scratch/locked.json" ;;
    *) return 1 ;;
  esac
}

while IFS=$'\t' read -r name want_rc want_line; do
  [ -z "$name" ] || [ "${name:0:1}" = "#" ] && continue
  count=$((count + 1))
  if [ "${name:0:1}" = "@" ]; then
    path=$(make_case "$name") || { echo "unknown case $name"; failures=$((failures + 1)); continue; }
    want_line=${want_line//@SCRATCH/$scratch}
    # Root reads a mode-000 file: that case is only meaningful for other users.
    if [ "$name" = "@unreadable" ] && [ "$(id -u)" -eq 0 ]; then continue; fi
  else
    path=$name
  fi
  out=$(cd "$dir" && timeout 20 "$meihua" validate "$path" 2>"$scratch/stderr")
  rc=$?
  if [ "$want_rc" -eq 0 ]; then got=$(printf '%s\n' "$out" | head -n 1); else got=$(head -n 1 "$scratch/stderr"); fi
  if [ "$rc" != "$want_rc" ] || [ "$got" != "$want_line" ]; then
    failures=$((failures + 1))
    printf 'FAIL %s\n  want exit %s: %s\n  got  exit %s: %s\n' "$name" "$want_rc" "$want_line" "$rc" "$got"
  fi
done <"$dir/MANIFEST"

# Every file of the folder is in the manifest (a new case without an expectation fails).
for f in "$dir"/*.json; do
  grep -q "^$(basename "$f")"$'\t' "$dir/MANIFEST" || { echo "FAIL $(basename "$f") is not in MANIFEST"; failures=$((failures + 1)); }
done
echo "hostile corpus: $count cases, $failures failed"
[ "$count" -ge 80 ] || { echo "fewer than 80 cases"; exit 1; }
[ "$failures" -eq 0 ]
