#!/usr/bin/env bash
# `meihua farm` on a real one-node Slurm cluster started here: its own munge key and
# munged, its own slurm.conf, slurmctld and slurmd on unused ports, all state in a
# temporary folder, every daemon stopped on every way out.
#
# Submits a 3-chunk render of a performance with a drum, with --video; kills one task on
# purpose and requeues it; checks the frames byte-equal a local `meihua render`, the
# video's frame count and audio stream (ffprobe), `farm status`, and that a resubmission
# renders only the chunk whose frame was damaged.
#
# Usage: farm_slurm.sh MEIHUA. Exit 77 (skipped) when Slurm or munge is not installed,
# except under CI=true, where that is a failure.
set -euo pipefail
MEIHUA=$1
SKIP=77
# The daemons live in sbin, which a user's PATH may lack.
PATH=$PATH:/usr/sbin:/sbin

fail() { echo "farm_slurm: FAIL: $*" >&2; exit 1; }
note() { echo "farm_slurm: $*" >&2; }

missing=()
for p in munged slurmctld slurmd sbatch squeue scontrol sinfo ffprobe ffmpeg; do
  command -v "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ "${CI:-}" = true ] && fail "missing ${missing[*]} (./run deps installs slurm-wlm munge)"
  note "skipped: missing ${missing[*]} (apt install slurm-wlm munge)"
  exit $SKIP
fi

# slurmd (Debian's Slurm 22.05) initialises its cgroup plugin whatever the proctrack and
# task plugins are, and cannot start without a mounted cgroup filesystem (some
# containers and chroots have none): say so instead of waiting for a node that never
# comes up.
if ! awk '$3 == "cgroup" || $3 == "cgroup2" { found = 1 } END { exit !found }' /proc/mounts; then
  [ "${CI:-}" = true ] && fail "no cgroup filesystem is mounted (/sys/fs/cgroup): slurmd cannot start without one"
  note "skipped: no cgroup filesystem is mounted (/sys/fs/cgroup), which slurmd needs"
  exit $SKIP
fi

# A short path: munge's socket must fit in a sockaddr_un.
T=$(mktemp -d /tmp/meihua-farm.XXXXXX)
chmod 700 "$T"
PIDS=()
cleanup() {
  local rc=$?
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill "${PIDS[i]}" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ $rc -ne 0 ]; then
    for f in "$T"/slurmctld.log "$T"/slurmd.log "$T"/out/logs/*; do
      [ -f "$f" ] && { echo "---- $f" >&2; tail -n 30 "$f" >&2; }
    done
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A TCP port no socket uses (local or remote side, IPv4 or IPv6), from /proc/net.
free_port() {
  local p hex
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 30000))
    hex=$(printf '%04X' "$p")
    if ! cat /proc/net/tcp /proc/net/tcp6 2>/dev/null | grep -qi ":$hex " && [ "$p" != "${CTL_PORT:-}" ]; then
      echo "$p"
      return 0
    fi
  done
  return 1
}
CTL_PORT=$(free_port) || fail "no free port"
D_PORT=$(free_port) || fail "no free port"
ME=$(id -un)

# munge: its own key, socket, pid and log files (it seeds its PRNG from getrandom).
mkdir -p "$T/munge" "$T/state" "$T/spool"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged -F --force --key-file="$T/munge/munge.key" --socket="$T/munge/socket" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/munge/munged.log" >"$T/munge/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$T/munge/socket" ] && break; sleep 0.1; done
[ -S "$T/munge/socket" ] || fail "munged did not start: $(cat "$T/munge/munged.log" 2>/dev/null)"

cat >"$T/slurm.conf" <<EOF
ClusterName=meihua-farm-test
SlurmctldHost=localhost
SlurmctldPort=$CTL_PORT
SlurmdPort=$D_PORT
SlurmUser=$ME
SlurmdUser=$ME
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=meihua Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N localhost >"$T/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 120); do
  sinfo -h -o %T 2>/dev/null | grep -qx idle && break
  sleep 0.5
done
sinfo -h -o %T 2>/dev/null | grep -qx idle || fail "the node did not come up: $(sinfo 2>&1 | tail -2)"
note "slurm up on ports $CTL_PORT/$D_PORT"

# A performance with a drum (the demo, 1 s of 440 Hz beside it).
"$MEIHUA" demo --write "$T/perf.json" >/dev/null
sed -i 's/^  "g": \(.*\)$/  "g": \1\n  "audio": "drum.wav",/' "$T/perf.json"
grep -q '"audio": "drum.wav"' "$T/perf.json" || fail "could not name the drum in perf.json"
ffmpeg -nostdin -loglevel error -f lavfi -i "sine=frequency=440:duration=1" "$T/drum.wav"
"$MEIHUA" validate "$T/perf.json" >/dev/null || fail "perf.json with the drum does not validate"

# Held, so the test can kill a task while it renders and release the video job itself.
out=$("$MEIHUA" farm submit "$T/perf.json" --out "$T/out" --frames 0:8 --chunk 3 --size 160x90 --quality draft \
  --video "$T/out.mp4" --sbatch-arg=--hold) || fail "farm submit failed: $out"
echo "$out" >&2
render_job=$(sed -n 's/^farm: render job \([0-9]*\):.*/\1/p' <<<"$out")
video_job=$(sed -n 's/^farm: video job \([0-9]*\) (after job \([0-9]*\)).*/\1/p' <<<"$out")
[ -n "$render_job" ] && [ -n "$video_job" ] || fail "no job ids in: $out"
grep -q -- "--array=0-2" "$T/out/render.sbatch" || fail "render.sbatch has no --array=0-2"
grep -q -- "--requeue" "$T/out/render.sbatch" || fail "render.sbatch has no --requeue"
scontrol show job "$video_job" | grep -q "Dependency=afterok:${render_job}" || fail "the video job does not wait for the array"

state() { scontrol show job -o "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
restarts() { scontrol show job -o "$1" 2>/dev/null | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p' | head -n 1; }
wait_for() {  # wait_for SECONDS COMMAND...: until the command succeeds
  local until=$((SECONDS + $1)); shift
  while ! "$@"; do
    [ $SECONDS -lt $until ] || return 1
    sleep 0.1
  done
}

# While those jobs are queued, another submission to the same folder is refused.
if again=$("$MEIHUA" farm submit "$T/perf.json" --out "$T/out" --frames 0:8 --chunk 3 --size 160x90 2>&1); then
  fail "a second submission while the first is queued was accepted: $again"
fi
grep -q "is still PENDING (wait for it, or scancel it)" <<<"$again" || fail "unexpected refusal: $again"

# Kill chunk 1's render while it runs (as the OOM killer would): the task requeues itself
# through Slurm. Slurm holds a requeued task back for two minutes (BeginTime); the test
# lets it start at once.
scontrol release "$render_job"
victim="${render_job}_1"
render_pid() {
  local id
  id=$(scontrol show job -o "$victim" 2>/dev/null | sed -n 's/^JobId=\([0-9]*\) .*JobState=RUNNING.*/\1/p')
  [ -n "$id" ] || return 1
  # The batch shell is local id 0; the render it started is its child ("-").
  pid=$(scontrol listpids "$id" 2>/dev/null | awk '$3 == "batch" && $4 == "-" {print $1; exit}')
  [ -n "$pid" ] && grep -q render "/proc/$pid/cmdline" 2>/dev/null
}
wait_for 120 render_pid || fail "task $victim's render never ran (state $(state "$victim"))"
kill -KILL "$pid"
note "killed the render of task $victim (pid $pid)"
requeued() { [ "$(restarts "$victim")" -ge 1 ] && [ "$(state "$victim")" = PENDING ]; }
wait_for 60 requeued || fail "task $victim was not requeued (state $(state "$victim"), Restarts=$(restarts "$victim"))"
scontrol update jobid="$victim" StartTime=now

array_done() {
  local s
  for i in 0 1 2; do
    s=$(state "${render_job}_$i")
    [ "$s" = COMPLETED ] || return 1
  done
}
wait_for 180 array_done || fail "the array did not complete: $(scontrol show job -o "$render_job" | sed -n 's/.*\(JobId=[^ ]*\).*\(JobState=[^ ]*\).*/\1 \2/p')"
scontrol release "$video_job"
video_done() { case "$(state "$video_job")" in COMPLETED) return 0 ;; FAILED | CANCELLED) fail "video job: $(state "$video_job")" ;; esac; return 1; }
wait_for 120 video_done || fail "the video job did not complete (state $(state "$video_job"), $(scontrol show job "$video_job" | grep -o 'Reason=[^ ]*'))"
[ "$(restarts "$victim")" -ge 1 ] || fail "task $victim shows no restart after completing"

# The frames equal a local render of the same frames, byte for byte.
"$MEIHUA" render "$T/perf.json" --out "$T/local" --frames 0:8 --size 160x90 --quality draft 2>/dev/null
for f in $(seq 0 8); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp -s "$T/out/$name" "$T/local/$name" || fail "$name differs from a local render"
done

# The video: 9 frames and the drum.
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$T/out.mp4")
[ "$frames" = 9 ] || fail "out.mp4 has $frames video frames, not 9"
audio=$(ffprobe -v error -select_streams a -show_entries stream=codec_type -of csv=p=0 "$T/out.mp4")
[ "$audio" = audio ] || fail "out.mp4 has no audio stream"

status=$("$MEIHUA" farm status "$T/out")
echo "$status" >&2
grep -q "9 of 9 frames (3 of 3 chunks complete)" <<<"$status" || fail "farm status: $status"
grep -q "video $T/out.mp4: written" <<<"$status" || fail "farm status does not see the video: $status"
grep -Eq "^job $render_job \(render\): COMPLETED 3, requeued 1 time" <<<"$status" || fail "farm status does not show the requeue: $status"

# A damaged frame (a write cut short) makes only its chunk render again.
head -c 100 "$T/local/frame_00004.png" >"$T/out/frame_00004.png"
"$MEIHUA" farm status "$T/out" --json | grep -q '"frames_present": 8' || fail "status does not see the damaged frame"
dry=$("$MEIHUA" farm submit "$T/perf.json" --out "$T/out" --frames 0:8 --chunk 3 --size 160x90 --quality draft --dry-run)
grep -q -- "--array=1$" <<<"$dry" || fail "a resubmission would not render only chunk 1: $dry"
out=$("$MEIHUA" farm submit "$T/perf.json" --out "$T/out" --frames 0:8 --chunk 3 --size 160x90 --quality draft)
again=$(sed -n 's/^farm: render job \([0-9]*\):.*/\1/p' <<<"$out")
[ -n "$again" ] || fail "no job id from the resubmission: $out"
again_done() { [ "$(state "${again}_1")" = COMPLETED ]; }
wait_for 120 again_done || fail "the resubmitted chunk did not complete"
cmp -s "$T/out/frame_00004.png" "$T/local/frame_00004.png" || fail "the resubmitted chunk's frame 4 differs"
"$MEIHUA" farm status "$T/out" | grep -q "9 of 9 frames" || fail "status after the resubmission"
note "ok: 9 frames byte-equal, video with 9 frames and audio, task requeued, resubmission rendered chunk 1 only"
