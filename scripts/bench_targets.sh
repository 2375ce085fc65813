#!/usr/bin/env bash
# Issue 27's targets, measured side by side in one run and printed with met / not met
# (scripts/bench.sh runs this last; record what it prints in bench/RESULTS.md):
#   - 640x480 PNG frames of the CMU walk at 400 frames/s end to end, and at least 25x the
#     matplotlib way (bench/plot_3d_motion.py, HumanML3D's plot_3d_motion) in the same run;
#     1280x720 at 150 frames/s; each with the default --jobs and with --jobs auto;
#   - a dataset to video at 8x real time or more: every clip of ../shared and data/ in a
#     manifest, repeated to KINEMA_BENCH_DATASET_MINUTES (default 20) minutes of motion,
#     640x480 MP4 at 30 frames/s through kinema batch;
#   - --jobs 2 against --jobs 1 on 2 cores: near-linear (at least 1.8x).
# Each figure is the median of RUNS interleaved runs (default 3), with the load average.
# Usage: scripts/bench_targets.sh [RUNS]   (after scripts/build.sh Release kinema)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-3}
build=${KINEMA_BUILD_DIR:-$root/build}
kinema=$build/kinema
shared=$root/../shared/mocap
asf=$shared/cmu/07-walk.asf
amc=$shared/cmu/07_05-walk.amc
[ -f "$amc" ] || { echo "bench_targets: $amc is missing (../shared)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
load() { cut -d' ' -f1 /proc/loadavg; }
verdict() {  # figure, target: met when figure >= target; else by how much
  awk -v f="$1" -v t="$2" 'BEGIN {if (f >= t) print "met"; else printf "not met (%.2fx short)\n", t / f}'
}

# The matplotlib way on the walk as HumanML3D's 22 joints (bench/humanml3d_bench.py's
# selection), 196 frames, through ffmpeg at 1000x1000 as its users run it.
matplotlib_ms=""
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$kinema" positions "$asf" "$amc" -o "$work/walk.csv"
  /usr/bin/python3 - "$work/walk.csv" "$work/walk.npy" <<'PY'
import csv, sys, numpy as np
names = ["root", "lhipjoint", "rhipjoint", "lowerback", "lfemur", "rfemur", "upperback",
         "ltibia", "rtibia", "thorax", "lfoot", "rfoot", "lowerneck", "lclavicle", "rclavicle",
         "head", "lclavicle", "rclavicle", "lhumerus", "rhumerus", "lradius", "rradius"]
frames = {}
for row in csv.DictReader(open(sys.argv[1])):
    frames.setdefault(int(row["frame"]), {})[row["bone"]] = [float(row[k]) for k in "xyz"]
keys = sorted(frames)
pick = [keys[int(i * len(keys) / 196)] for i in range(196)]
joints = np.array([[frames[f][n] for n in names] for f in pick]) * 0.056444
np.save(sys.argv[2], joints)
PY
  started=$(date +%s.%N)
  /usr/bin/python3 "$root/bench/plot_3d_motion.py" "$work/walk.npy" "$work/matplotlib.mp4" 20 \
    >/dev/null 2>&1
  matplotlib_ms=$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", (b - a) * 1000 / 196}')
fi

# The walk's 517 frames, interleaved: default --jobs and --jobs auto, at both sizes.
: >"$work/fps"
for _ in $(seq "$runs"); do
  for size in 640x480 1280x720; do
    for jobs in default auto 1 2; do
      rm -rf "$work/frames"
      option=(); [ "$jobs" = default ] || option=(--jobs "$jobs")
      /usr/bin/time -f '%e' -o "$work/time" "$kinema" render "$asf" "$amc" --size "$size" -q \
        "${option[@]}" -o "$work/frames/f_%05d.png"
      echo "$size $jobs $(awk -v s="$(cat "$work/time")" 'BEGIN {print 517 / s}') $(load)" >>"$work/fps"
    done
  done
done
fps() { awk -v s="$1" -v j="$2" '$1 == s && $2 == j {print $3}' "$work/fps" | median; }
loads() { awk '{print $4}' "$work/fps" | sort -g | sed -n '1p;$p' | paste -sd- ; }

# The dataset: each clip once per pass, passes until the minutes of motion are reached.
minutes=${KINEMA_BENCH_DATASET_MINUTES:-20}
clips=()
for c in "$shared/cmu/07-walk.asf,$shared/cmu/07_05-walk.amc" "$shared/cmu/09-run.asf,$shared/cmu/09_06-run.amc" \
         "$root/data/sample.asf,$root/data/sample.amc"; do clips+=("$c"); done
for b in "$shared"/bvh/*.bvh; do clips+=("$b,"); done
pass_seconds=0
for c in "${clips[@]}"; do
  IFS=, read -r skeleton motion <<<"$c"
  s=$("$kinema" info "$skeleton" ${motion:+"$motion"} | awk '$1 == "duration" {print $2}')
  pass_seconds=$(awk -v a="$pass_seconds" -v b="$s" 'BEGIN {print a + b}')
done
passes=$(awk -v m="$minutes" -v p="$pass_seconds" 'BEGIN {n = int(m * 60 / p + 0.5); print n < 1 ? 1 : n}')
motion_seconds=$(awk -v n="$passes" -v p="$pass_seconds" 'BEGIN {print n * p}')
echo "skeleton,motion,output,size" >"$work/dataset.csv"
for k in $(seq "$passes"); do
  i=0
  for c in "${clips[@]}"; do
    echo "$c,$work/videos/p${k}_$i.mp4,640x480" >>"$work/dataset.csv"; i=$((i + 1))
  done
done
: >"$work/video"
for _ in $(seq "$runs"); do
  for jobs in default auto; do
    rm -rf "$work/videos"
    option=(); [ "$jobs" = default ] || option=(--jobs "$jobs")
    /usr/bin/time -f '%e' -o "$work/time" "$kinema" batch -q "${option[@]}" "$work/dataset.csv"
    echo "$jobs $(awk -v m="$motion_seconds" -v s="$(cat "$work/time")" 'BEGIN {print m / s}')" >>"$work/video"
  done
done
video() { awk -v j="$1" '$1 == j {print $2}' "$work/video" | median; }

f640=$(fps 640x480 default); a640=$(fps 640x480 auto)
f720=$(fps 1280x720 default); a720=$(fps 1280x720 auto)
best640=$(printf '%s\n%s\n' "$f640" "$a640" | sort -g | tail -1)
best720=$(printf '%s\n%s\n' "$f720" "$a720" | sort -g | tail -1)
scaling=$(awk -v a="$(fps 640x480 2)" -v b="$(fps 640x480 1)" 'BEGIN {printf "%.2f", a / b}')
vdefault=$(video default); vauto=$(video auto)
vbest=$(printf '%s\n%s\n' "$vdefault" "$vauto" | sort -g | tail -1)
echo "issue 27's targets ($(nproc) CPUs; medians of $runs interleaved runs; load average $(loads))"
printf '%-58s %-34s %s\n' target measured verdict
printf '%-58s %-34s %s\n' "640x480 PNG frames: 400 frames/s" \
  "$(printf '%.1f (--jobs auto %.1f)' "$f640" "$a640")" "$(verdict "$best640" 400)"
if [ -n "$matplotlib_ms" ]; then
  ratio=$(awk -v f="$best640" -v m="$matplotlib_ms" 'BEGIN {printf "%.1f", f * m / 1000}')
  printf '%-58s %-34s %s\n' "640x480: at least 25x the matplotlib way ($matplotlib_ms ms/frame)" \
    "${ratio}x" "$(verdict "$ratio" 25)"
else
  printf '%-58s %-34s %s\n' "640x480: at least 25x the matplotlib way" "no matplotlib" "not measured"
fi
printf '%-58s %-34s %s\n' "1280x720 PNG frames: 150 frames/s" \
  "$(printf '%.1f (--jobs auto %.1f)' "$f720" "$a720")" "$(verdict "$best720" 150)"
printf '%-58s %-34s %s\n' "dataset to 640x480 MP4 (${motion_seconds} s of motion): 8x real time" \
  "$(printf '%.2fx (--jobs auto %.2fx)' "$vdefault" "$vauto")" "$(verdict "$vbest" 8)"
printf '%-58s %-34s %s\n' "--jobs 2 against --jobs 1, 640x480: near-linear (1.8x)" \
  "$(printf '%sx (%.1f against %.1f frames/s)' "$scaling" "$(fps 640x480 2)" "$(fps 640x480 1)")" \
  "$(verdict "$scaling" 1.8)"
