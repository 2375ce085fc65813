#!/usr/bin/env bash
# End-to-end throughput of `kinema render` on the CMU 07_05 walk (../shared) at 640x480 and
# 1280x720 with the default look: frames per second, peak resident memory, bytes per frame,
# and the encode floor (the same frames encoded from memory alone, same level, same number
# of threads) with the ratio end-to-end / floor. Each is the median of RUNS runs (default 3;
# machines here are shared and noisy). Record what it prints in bench/RESULTS.md.
# Last, issue 27's targets, each with met / not met (the "targets" table, below).
# Usage: scripts/bench.sh [RUNS] [all|video|scenes|targets]   (video: only the video table;
# scenes: only several motions against one; targets: only the targets table; none of these
# needs the Google Benchmark programs)
# KINEMA_BENCH_BUILT=1: the build directory is up to date; skip the build.
# KINEMA_BENCH_DATASET_MINUTES: minutes of motion in the dataset-to-video target (default 20).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-3}
tables=${2:-all}
"$root/scripts/bootstrap.sh"
[ "${KINEMA_BENCH_BUILT:-}" = 1 ] || "$root/scripts/build.sh" Release >/dev/null
build=${KINEMA_BUILD_DIR:-$root/build}
asf="$root/../shared/mocap/cmu/07-walk.asf"
amc="$root/../shared/mocap/cmu/07_05-walk.amc"
[ -f "$amc" ] || { echo "bench: $amc is missing (../shared)" >&2; exit 2; }
command -v /usr/bin/time >/dev/null || { echo "bench: needs /usr/bin/time (Debian package time)" >&2; exit 2; }
threads=$(nproc)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }

[ "$tables" = all ] && printf '%-9s %8s %10s %9s %11s %7s\n' size frames/s "peak MB" KB/frame "floor f/s" ratio
for size in 640x480 1280x720; do
  [ "$tables" = all ] || break
  : >"$work/fps"; : >"$work/rss"; : >"$work/floor"
  for _ in $(seq "$runs"); do
    rm -rf "$work/frames"
    /usr/bin/time -f '%e %M' -o "$work/time" "$build/kinema" render "$asf" "$amc" \
      --size "$size" -q -o "$work/frames/f_%05d.png"
    read -r seconds rss_kb <"$work/time"
    frames=$(find "$work/frames" -name '*.png' | wc -l)
    awk -v f="$frames" -v s="$seconds" 'BEGIN {print f / s}' >>"$work/fps"
    awk -v k="$rss_kb" 'BEGIN {print k / 1024}' >>"$work/rss"
    bytes=$(du -cb "$work/frames"/*.png | tail -1 | cut -f1)
    read -r _ _ floor_fps _ < <("$build/bench/kinema_encode_floor" "$work/frames" 1 "$threads")
    echo "$floor_fps" >>"$work/floor"
  done
  fps=$(median <"$work/fps"); rss=$(median <"$work/rss"); floor=$(median <"$work/floor")
  kb=$(awk -v b="$bytes" -v f="$frames" 'BEGIN {printf "%.1f", b / f / 1000}')
  printf '%-9s %8.1f %10.0f %9s %11.1f %7.2f\n' "$size" "$fps" "$rss" "$kb" "$floor" \
    "$(awk -v a="$floor" -v b="$fps" 'BEGIN {print a / b}')"
done
[ "$tables" != all ] || echo "(medians of $runs runs; $threads threads; the whole process, start-up included)"

# Video against frames (issue 8): the same 517 frames at 640x480 as PNGs and as one MP4
# (--fps-out 120, the motion's own rate, so nothing is resampled), then the default MP4
# (30 frames/s: 130 frames) and GIF (its default 15 frames/s: 65 frames). Runs interleaved, so that a change in the machine's load
# touches all alike.
targets() { "$root/scripts/bench_targets.sh" "$runs"; }
if [ "$tables" = targets ]; then targets; exit 0; fi

# Several motions in one picture (issue 25: three overlaid at least a third of one motion's
# rate): the walk, and two retimings of it at other rates (1.25x at 30 frames/s, 0.8x at 60),
# overlaid, against the walk alone; PNG frames and a 30 frames/s MP4, interleaved.
scenes() {
  local name speed rate
  for name in fast:1.25:30 slow:0.8:60; do
    IFS=: read -r name speed rate <<<"$name"
    "$build/kinema" warp "$asf" "$amc" --speed "$speed" -o "$work/$name-120.amc"
    "$build/kinema" warp "$asf" "$work/$name-120.amc" --fps "$rate" -o "$work/$name.amc"
  done
  local three=("$asf" "$amc" "$asf" "$work/fast.amc" "$asf" "$work/slow.amc")
  : >"$work/s1_png"; : >"$work/s3_png"; : >"$work/s1_mp4"; : >"$work/s3_mp4"
  for _ in $(seq "$runs"); do
    for kind in 1_png 3_png 1_mp4 3_mp4; do
      local count=${kind%%_*} out=${kind##*_} args=("$asf" "$amc")
      [ "$count" = 3 ] && args=("${three[@]}")
      rm -rf "$work/scene"
      local target="$work/scene/f_%05d.png"; [ "$out" = mp4 ] && target="$work/scene/v.mp4"
      /usr/bin/time -f '%e' -o "$work/time" "$build/kinema" render "${args[@]}" -q -o "$target"
      local made=1; [ "$out" = png ] && made=$(find "$work/scene" -name '*.png' | wc -l)
      [ "$out" = mp4 ] && made=$(ffprobe -v error -count_frames -select_streams v:0 \
        -show_entries stream=nb_read_frames -of csv=p=0 "$target")
      awk -v f="$made" -v s="$(cat "$work/time")" 'BEGIN {print f / s}' >>"$work/s$kind"
    done
  done
  printf '%-24s %12s %12s %7s\n' output "one f/s" "three f/s" ratio
  for out in png mp4; do
    local one three_fps; one=$(median <"$work/s1_$out"); three_fps=$(median <"$work/s3_$out")
    printf '%-24s %12.1f %12.1f %7.2f\n' "$out, 640x480" "$one" "$three_fps" \
      "$(awk -v a="$three_fps" -v b="$one" 'BEGIN {print a / b}')"
  done
  echo "(medians of $runs interleaved runs, the whole process; the target: ratio at least 0.33)"
}
if [ "$tables" = scenes ]; then scenes; exit 0; fi

echo
printf '%-22s %8s %9s %10s\n' output frames frames/s "KB total"
: >"$work/v_png"; : >"$work/v_mp4"; : >"$work/v_mp4_30"; : >"$work/v_gif"
for _ in $(seq "$runs"); do
  rm -rf "$work/vframes"
  /usr/bin/time -f '%e' -o "$work/time" "$build/kinema" render "$asf" "$amc" -q \
    -o "$work/vframes/f_%05d.png"
  echo "$(cat "$work/time")" >>"$work/v_png"
  for kind in mp4:120 mp4_30:30 gif:15; do
    name=${kind%%:*}; rate=${kind##*:}
    extension=${name%%_*}
    /usr/bin/time -f '%e' -o "$work/time" "$build/kinema" render "$asf" "$amc" -q \
      --fps-out "$rate" -o "$work/v.$extension"
    echo "$(cat "$work/time")" >>"$work/v_$name"
    stat -c %s "$work/v.$extension" >"$work/size_$name"
  done
done
png_bytes=$(du -cb "$work/vframes"/*.png | tail -1 | cut -f1)
row() {  # label, frames, seconds file, bytes
  local seconds; seconds=$(median <"$2")
  printf '%-22s %8d %9.1f %10.0f\n' "$1" "$3" "$(awk -v f="$3" -v s="$seconds" 'BEGIN {print f / s}')" \
    "$(awk -v b="$4" 'BEGIN {print b / 1000}')"
}
row "PNG frames" "$work/v_png" 517 "$png_bytes"
row "MP4, --fps-out 120" "$work/v_mp4" 517 "$(cat "$work/size_mp4")"
row "MP4, 30 frames/s" "$work/v_mp4_30" 130 "$(cat "$work/size_mp4_30")"
row "GIF, 15 frames/s" "$work/v_gif" 65 "$(cat "$work/size_gif")"
echo "(640x480, medians of $runs interleaved runs, the whole process)"
# Issue 8's requirement: writing the motion as an MP4 at least as fast as writing it as PNG
# frames, at the same size; with the defaults (the MP4 at 30 frames/s), and frame for frame
# (the MP4 at the motion's 120), where H.264 costs more CPU a frame than a PNG (RESULTS.md).
awk -v p="$(median <"$work/v_png")" -v m="$(median <"$work/v_mp4_30")" -v e="$(median <"$work/v_mp4")" \
  'BEGIN {printf "the motion as MP4 (30 frames/s) against PNG frames: %.1f s against %.1f s, %.2fx as fast\n", m, p, p / m
          printf "frame for frame (MP4 at 120 frames/s): %.2fx the PNG frames/s\n", p / e}'
uptime
[ "$tables" = video ] || { echo; scenes; echo; targets; }
