#!/usr/bin/env bash
# A real Slurm cluster on this one machine: renders the sample as a job array of 3 shards
# with `kinema render --shard auto`, checks that together they wrote exactly the files of
# one single run, byte for byte, then re-submits the array with --skip-existing and checks
# that nothing was rendered again. Then the same for a manifest of jobs (frames and videos)
# with `kinema batch MANIFEST.csv --shard auto`.
#
# Usage: scripts/slurm-test.sh [--if-enabled] [PATH/TO/kinema]
#   PATH/TO/kinema  the binary to test (default: build/kinema, built with scripts/build.sh
#                   Release when missing)
#   --if-enabled    skip (exit 77, ctest's SKIP_RETURN_CODE) unless CI or KINEMA_SLURM_TEST=1
#                   is set: ctest runs it this way, so that `scripts/test.sh` on a new
#                   machine does not install and start Slurm unasked, while CI does.
#
# Installs Debian's slurm-wlm and munge when missing (needs root or sudo, and the package
# mirror). Everything it starts, munged with its own key and socket, slurmctld and slurmd,
# runs from a temporary directory with a generated slurm.conf and free ports, so it touches
# no system-wide Slurm or MUNGE set-up; the daemons are stopped and the directory removed on
# exit, whatever happens. Exit status 0 when all checks pass, 1 with a message otherwise.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

if [ "${1:-}" = "--if-enabled" ]; then
  shift
  if [ -z "${CI:-}" ] && [ "${KINEMA_SLURM_TEST:-}" != 1 ]; then
    echo "slurm-test: skipped (set KINEMA_SLURM_TEST=1 to run it; CI always does)"
    exit 77
  fi
fi

say() { echo "slurm-test: $*" >&2; }
die() {
  say "FAILED: $*"
  exit 1
}

# --- kinema -------------------------------------------------------------------------------
kinema=${1:-${KINEMA_BUILD_DIR:-$root/build}/kinema}
if [ ! -x "$kinema" ]; then
  [ $# -eq 0 ] || die "$kinema is not an executable"
  say "building kinema (scripts/build.sh Release)"
  "$root/scripts/bootstrap.sh"
  "$root/scripts/build.sh" Release
fi
kinema=$(cd "$(dirname "$kinema")" && pwd)/$(basename "$kinema")

# --- packages -----------------------------------------------------------------------------
packages=(slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || die "need root or sudo to install ${missing[*]}"
    sudo=(sudo)
  fi
  # The packages' own scripts would start the system's munge and Slurm services (where
  # there is an init system): this test starts its own, so keep them from starting any.
  policy=/usr/sbin/policy-rc.d
  made_policy=
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' | "${sudo[@]}" tee "$policy" >/dev/null
    "${sudo[@]}" chmod 755 "$policy"
    made_policy=1
  fi
  export DEBIAN_FRONTEND=noninteractive
  installed=0
  "${sudo[@]}" apt-get update -q && \
    "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" && installed=1
  [ -z "$made_policy" ] || "${sudo[@]}" rm -f "$policy"
  [ "$installed" = 1 ] || die "could not install ${missing[*]}"
fi
[ "$(id -u)" -eq 0 ] || die "must run as root: slurmd runs the jobs as root here (SlurmUser=root)"
for tool in munged slurmctld slurmd sbatch sinfo squeue scancel; do
  command -v "$tool" >/dev/null || die "$tool not found after installing ${packages[*]}"
done

# --- a temporary cluster ------------------------------------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/kinema-slurm.XXXXXX")
chmod 700 "$tmp"
pids=()
cleanup() {
  local status=$?
  trap - EXIT
  if [ ${#pids[@]} -gt 0 ]; then
    # Jobs still queued or running (after a failure) go first, then the daemons, newest first.
    [ -z "${SLURM_CONF:-}" ] || timeout 10 scancel --quiet --user=root 2>/dev/null || true
    local i
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
      for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
      kill -9 "${pids[i]}" 2>/dev/null || true
      wait "${pids[i]}" 2>/dev/null || true
    done
  fi
  if [ "$status" -ne 0 ] && [ -d "$tmp/log" ]; then
    for log in "$tmp"/log/*; do
      [ -s "$log" ] || continue
      # A daemon's standard error repeats its log file, once that is open.
      [[ "$log" != *.out ]] || [ ! -s "${log%.out}.log" ] || continue
      say "--- last lines of $(basename "$log") ---"
      tail -n 25 "$log" >&2
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
mkdir -p "$tmp"/{munge,state,spool,log,run,out}

# A TCP port nobody listens on (from /proc, since ss and netstat may be missing).
listening=$(for table in /proc/net/tcp /proc/net/tcp6; do
  [ -r "$table" ] && tail -n +2 "$table"
done | while read -r _ address _ state _; do
  [ "$state" != 0A ] || echo $((16#${address##*:}))  # 0A: LISTEN
done | sort -un)
free_port() {
  local port
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 40000))
    if ! grep -qx "$port" <<<"$listening" && [ "$port" != "${1:-}" ]; then
      echo "$port"
      return
    fi
  done
  die "no free TCP port found"
}
ctld_port=$(free_port)
slurmd_port=$(free_port "$ctld_port")

# MUNGE: a key of our own, made afresh (munged refuses keys others can read), and a socket
# under $tmp, so that a system munged and its /etc/munge/munge.key stay as they are.
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >>"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || die "munged did not start"
munge --socket="$socket" -n | unmunge --socket="$socket" >/dev/null ||
  die "munged does not encode and decode credentials"

host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(awk '/^MemTotal:/ { print int($2 / 1024 * 0.9) }' /proc/meminfo)
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<EOF
# Generated by kinema's scripts/slurm-test.sh: one machine is controller and compute node.
ClusterName=kinematest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups in a container: track processes through /proc, bind no tasks to cores.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
# Trust the node's line below over what slurmd detects (containers report odd topologies).
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=kinema Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -f "$SLURM_CONF" >>"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >>"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)

say "waiting for node $host to be idle (controller port $ctld_port, slurmd port $slurmd_port)"
state=
for _ in $(seq 120); do
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || die "a daemon exited (pid $pid)"; done
  state=$(sinfo --noheader --nodes="$host" --format=%t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || die "node $host is '${state:-not known}' after 60 s, not idle"

# --- the test -----------------------------------------------------------------------------
asf=$root/data/sample.asf
amc=$root/data/sample.amc
render=(render "$asf" "$amc" --size 96x72 --frames 1:396:9)  # 44 frames across the motion

"$kinema" "${render[@]}" -q -o "$tmp/out/single/f_%05d.png" || die "the single run failed"
expected=$(find "$tmp/out/single" -type f | wc -l)
[ "$expected" -eq 44 ] || die "the single run wrote $expected files, not 44"

# The job script: each array task renders its own shard into the same directory.
cat >"$tmp/render-shard.sh" <<EOF
#!/bin/sh
echo "task \$SLURM_ARRAY_TASK_ID of \$SLURM_ARRAY_TASK_COUNT on \$(hostname -s)"
exec '$kinema' render '$asf' '$amc' --size 96x72 --frames 1:396:9 \\
  -o '$tmp/out/sharded/f_%05d.png' --shard auto "\$@"
EOF
chmod 755 "$tmp/render-shard.sh"

submit() {  # submit NAME SCRIPT [kinema options...]: a 3-task array; waits for all of it
  local name=$1 script=$2
  shift 2
  local started=$SECONDS
  timeout 300 sbatch --wait --quiet --array=0-2 --job-name="kinema-$name" --ntasks=1 \
    --cpus-per-task=1 --chdir="$tmp" --output="$tmp/log/$name-%a.log" \
    "$script" "$@" || die "the $name job array failed (sbatch --wait)"
  say "$name: 3 array tasks done in $((SECONDS - started)) s"
}

submit shards "$tmp/render-shard.sh"
diff -r "$tmp/out/single" "$tmp/out/sharded" >&2 ||
  die "the shards together did not write exactly the files of one run"
say "the 3 shards wrote exactly the single run's $expected files, byte for byte"
for task in 0 1 2; do
  grep -q ", shard $task/3" "$tmp/log/shards-$task.log" ||
    die "array task $task did not render shard $task/3: $(cat "$tmp/log/shards-$task.log")"
done

# Re-submitted with --skip-existing: nothing is rendered again, no file is touched.
stamps() { find "$tmp/out/sharded" -type f -printf '%P %i %T@\n' | sort; }
before=$(stamps)
submit resume "$tmp/render-shard.sh" --skip-existing
[ "$(stamps)" = "$before" ] || die "--skip-existing rewrote files"
skipped=0
for task in 0 1 2; do
  log=$tmp/log/resume-$task.log
  grep -q "wrote 0 frames" "$log" || die "array task $task rendered again: $(cat "$log")"
  n=$(sed -n 's/.*skipped \([0-9]*\) that existed.*/\1/p' "$log")
  skipped=$((skipped + ${n:-0}))
done
[ "$skipped" -eq "$expected" ] || die "the re-submitted array skipped $skipped frames, not $expected"
say "the re-submitted array with --skip-existing skipped all $skipped frames and touched none"

# --- kinema batch over a manifest, as a job array -----------------------------------------
# Five jobs, frames and videos, outputs relative to the manifest's directory: job k goes to
# shard k mod 3, so the shards get 2, 2 and 1 jobs. The same manifest in two directories:
# one single run, one job array.
for run in single sharded; do
  mkdir -p "$tmp/batch/$run"
  cat >"$tmp/batch/$run/jobs.csv" <<EOF
skeleton,motion,output,size,frames,camera,fps-out
$asf,$amc,a/f_%05d.png,96x72,1:396:33,,
$asf,$amc,walk.mp4,96x72,1:200,,
$asf,$amc,b/f_%05d.png,64x48,100:140:8,fixed,
$asf,$amc,walk.gif,80x60,1:200,,10
$asf,$amc,walk.webm,64x48,150:300,fixed,
EOF
done
"$kinema" batch -q "$tmp/batch/single/jobs.csv" || die "the single batch run failed"
batch_files=$(find "$tmp/batch/single" -type f | wc -l)
[ "$batch_files" -eq 22 ] || die "the single batch run wrote $batch_files files, not 22"

cat >"$tmp/batch-shard.sh" <<EOF
#!/bin/sh
echo "task \$SLURM_ARRAY_TASK_ID of \$SLURM_ARRAY_TASK_COUNT on \$(hostname -s)"
exec '$kinema' batch '$tmp/batch/sharded/jobs.csv' --shard auto "\$@"
EOF
chmod 755 "$tmp/batch-shard.sh"

submit batch "$tmp/batch-shard.sh"
# For a video that differs: whether its decoded frames differ, and from which frame on, or
# only the bytes around them (the container's). The lossy encoders' own choices show as
# decoded frames that differ too; which frames tells a single bad frame from a drift.
explain_video() {
  if ! command -v ffmpeg >/dev/null; then return; fi
  ffmpeg -v error -i "$1" -f framemd5 - >"$tmp/a.framemd5" 2>&1 || true
  ffmpeg -v error -i "$2" -f framemd5 - >"$tmp/b.framemd5" 2>&1 || true
  if cmp -s "$tmp/a.framemd5" "$tmp/b.framemd5"; then
    say "$(basename "$1"): the decoded frames are the same; the encoded bytes are not"
  else
    say "$(basename "$1"): decoded frames differ (framemd5, < single, > sharded):"
    diff "$tmp/a.framemd5" "$tmp/b.framemd5" | head -8 >&2 || true
  fi
}
# For a PNG that differs: whether its pixels do (kinema diff), or only its encoded bytes.
explain_png() {
  "$kinema" diff "$1" "$2" 2>&1 | grep -E "Max error|pixels" | sed "s|^|slurm-test: $(basename "$1"): |" >&2 || true
}
if ! diff -r "$tmp/batch/single" "$tmp/batch/sharded" >&2; then
  for video in "$tmp/batch/single"/*.mp4 "$tmp/batch/single"/*.webm "$tmp/batch/single"/*.gif; do
    other=$tmp/batch/sharded/$(basename "$video")
    [ -f "$video" ] && [ -f "$other" ] && ! cmp -s "$video" "$other" && explain_video "$video" "$other"
  done
  for png in "$tmp/batch/single"/*/*.png; do
    other=$tmp/batch/sharded/${png#"$tmp/batch/single/"}
    [ -f "$other" ] && ! cmp -s "$png" "$other" && explain_png "$png" "$other"
  done
  die "the batch shards together did not write exactly the files of one batch run"
fi
for task in 0 1 2; do
  jobs=$((task < 2 ? 2 : 1))
  grep -q "batch: $jobs of $jobs jobs\? done, .*shard $task/3" "$tmp/log/batch-$task.log" ||
    die "array task $task did not run its $jobs jobs of shard $task/3: $(cat "$tmp/log/batch-$task.log")"
done
say "the 3 batch shards wrote exactly the single batch run's $batch_files files, byte for byte"

stamps() { find "$tmp/batch/sharded" -type f -printf '%P %i %T@\n' | sort; }
before=$(stamps)
submit batch-resume "$tmp/batch-shard.sh" --skip-existing
[ "$(stamps)" = "$before" ] || die "batch --skip-existing rewrote files"
for task in 0 1 2; do
  log=$tmp/log/batch-resume-$task.log
  grep -q "done, 0 frames in" "$log" || die "array task $task rendered again: $(cat "$log")"
done
say "the re-submitted batch array with --skip-existing rendered nothing and touched no file"
say "PASSED"
