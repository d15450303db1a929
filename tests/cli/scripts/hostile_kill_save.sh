#!/usr/bin/env bash
# SIGKILLs `meihua demo --write FILE` at random moments, TRIALS times (default 200), and
# checks after every kill that FILE is byte for byte one of the two complete versions
# being alternated (the old or the new), and after every save that completes (and at the
# end) that no temporary file of ours is left beside it.
# Usage: hostile_kill_save.sh MEIHUA SCRATCH_DIR [TRIALS]
set -euo pipefail
meihua=$1 dir=$2 trials=${3:-200}
rm -rf "$dir"; mkdir -p "$dir"
file="$dir/perf.json"
fail() { echo "hostile_kill_save: $*" >&2; exit 1; }
temporaries() { find "$dir" -maxdepth 1 -name '.perf.json.*.meihua-tmp' | wc -l; }

# The two versions: the demo, and the demo lengthened to many keys (a longer write).
"$meihua" demo --write "$dir/a.json" >/dev/null
"$meihua" demo --write "$dir/b.json" --min-keys 20000 >/dev/null
cmp -s "$dir/a.json" "$dir/b.json" && fail "the two versions are the same"
cp "$dir/a.json" "$file"

# How long a save of the long version takes, to spread the kills over all of it.
start=$(date +%s%N)
"$meihua" demo --write "$file" --min-keys 20000 >/dev/null
span_us=$(( ($(date +%s%N) - start) / 1000 ))
cmp -s "$file" "$dir/b.json" || fail "a save that was not killed wrote something else"
[ "$(temporaries)" -eq 0 ] || fail "a completed save left a temporary"

killed=0 completed=0
for ((i = 0; i < trials; i++)); do
  if cmp -s "$file" "$dir/a.json"; then args=(--min-keys 20000); else args=(); fi
  "$meihua" demo --write "$file" "${args[@]}" >/dev/null 2>&1 &
  pid=$!
  delay_us=$(( (RANDOM * 32768 + RANDOM) % (span_us + 1) ))
  sleep "$(printf '0.%06d' "$delay_us")"
  if kill -KILL "$pid" 2>/dev/null; then :; fi
  if wait "$pid" 2>/dev/null; then
    completed=$((completed + 1))
    [ "$(temporaries)" -eq 0 ] || fail "trial $i: a completed save left $(temporaries) temporaries"
  else
    killed=$((killed + 1))
  fi
  cmp -s "$file" "$dir/a.json" || cmp -s "$file" "$dir/b.json" ||
    fail "trial $i (killed after ${delay_us} us): $file is neither the old nor the new complete file"
done
# The next save removes what the killed ones left.
"$meihua" demo --write "$file" >/dev/null
cmp -s "$file" "$dir/a.json" || fail "the final save wrote something else"
left=$(temporaries)
[ "$left" -eq 0 ] || fail "$left temporaries left after the final save"
[ "$killed" -ge $((trials / 4)) ] || fail "only $killed of $trials saves were killed (the kills came too late)"
echo "hostile_kill_save: $trials trials ($killed killed, $completed completed), always the old or the new file, no temporary left"
