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
# Anything beside the target and the two versions is a left-over temporary (of any name).
temporaries() { find "$dir" -mindepth 1 -maxdepth 1 ! -name perf.json ! -name a.json ! -name b.json | wc -l; }

# The two versions: the demo, and the demo lengthened to many keys (a longer write).
"$meihua" demo --write "$dir/a.json" >/dev/null
"$meihua" demo --write "$dir/b.json" --min-keys 4000 >/dev/null
cmp -s "$dir/a.json" "$dir/b.json" && fail "the two versions are the same"
cp "$dir/a.json" "$file"

# How long each save takes (generation, then the write at the end): half the kills come
# anywhere in it, half once the temporary file exists.
span_of() {
  local start; start=$(date +%s%N)
  "$meihua" demo --write "$file" "$@" >/dev/null
  echo $(( ($(date +%s%N) - start) / 1000 ))
}
span_b=$(span_of --min-keys 4000)
cmp -s "$file" "$dir/b.json" || fail "a save that was not killed wrote something else"
span_a=$(span_of)
cmp -s "$file" "$dir/a.json" || fail "a save that was not killed wrote something else"
[ "$(temporaries)" -eq 0 ] || fail "a completed save left a temporary"

killed=0 completed=0 mid_write=0
for ((i = 0; i < trials; i++)); do
  if cmp -s "$file" "$dir/a.json"; then args=(--min-keys 4000); span_us=$span_b; else args=(); span_us=$span_a; fi
  "$meihua" demo --write "$file" "${args[@]}" >/dev/null 2>&1 &
  pid=$!
  if (( i % 2 == 0 )); then
    # Anywhere in the run.
    delay_us=$(( (RANDOM * 32768 + RANDOM) % (span_us * 11 / 10 + 1) ))
    sleep "$(printf '0.%06d' "$delay_us")"
  else
    # Once the temporary exists (the write has begun): at once (every other time: on a
    # fast machine the write is over before `sleep` has even started), or within the next
    # few milliseconds.
    deadline=$(( $(date +%s%N) + span_us * 3000 ))
    while ! compgen -G "$dir/.perf.json.*.meihua-tmp" >/dev/null && kill -0 "$pid" 2>/dev/null &&
          [ "$(date +%s%N)" -lt "$deadline" ]; do :; done
    if (( i % 4 == 1 )); then
      delay_us=0
    else
      delay_us=$(( RANDOM % 3000 ))
      sleep "$(printf '0.%06d' "$delay_us")"
    fi
  fi
  if kill -KILL "$pid" 2>/dev/null; then :; fi
  if wait "$pid" 2>/dev/null; then
    completed=$((completed + 1))
    [ "$(temporaries)" -eq 0 ] || fail "trial $i: a completed save left $(temporaries) temporaries"
  else
    killed=$((killed + 1))
    [ "$(temporaries)" -gt 0 ] && mid_write=$((mid_write + 1))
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
[ "$mid_write" -ge 1 ] || fail "no kill landed while the file was being written ($killed killed, $completed completed)"
echo "hostile_kill_save: $trials trials ($killed killed, $mid_write of them while writing, $completed completed):" \
  "always the old or the new file, no temporary left after the next save"
