#!/usr/bin/env bash
# Odd command-line arguments: runs each line of ARGUMENTS (EXIT<TAB>FIRST STDERR LINE<TAB>
# ARGS, ARGS split at spaces, '' standing for an empty argument, @OUT for a scratch
# folder) and checks the exit code and the exact first line of stderr.
# Usage: hostile_args.sh MEIHUA ARGUMENTS SCRATCH_DIR
set -uo pipefail
meihua=$1 list=$2 scratch=$3
rm -rf "$scratch"; mkdir -p "$scratch"
failures=0 count=0
while IFS=$'\t' read -r want_rc want_line args; do
  [ -z "$want_rc" ] || [ "${want_rc:0:1}" = "#" ] && continue
  count=$((count + 1))
  argv=()
  for a in $args; do
    case "$a" in
      "''") argv+=("") ;;
      @OUT*) argv+=("$scratch/out${a#@OUT}") ;;
      *) argv+=("$a") ;;
    esac
  done
  timeout 120 "$meihua" "${argv[@]}" >/dev/null 2>"$scratch/stderr"
  rc=$?
  got=$(head -n 1 "$scratch/stderr")
  got=${got//$scratch/@SCRATCH}
  if [ "$rc" != "$want_rc" ] || [ "$got" != "$want_line" ]; then
    failures=$((failures + 1))
    printf 'FAIL meihua %s\n  want exit %s: %s\n  got  exit %s: %s\n' "$args" "$want_rc" "$want_line" "$rc" "$got"
  fi
done <"$list"
echo "hostile arguments: $count cases, $failures failed"
[ "$failures" -eq 0 ]
