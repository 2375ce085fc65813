#!/usr/bin/env bash
# Blender's BVH importer as a real client of the BVH files kinema writes (issue 8): makes BVH
# files with kinema (both CMU ASF/AMC clips converted, every ../shared/mocap/bvh/*.bvh
# normalised by `convert`, and one `warp` of a BVH), imports each into Blender
# (scripts/blender_bvh_positions.py) and compares Blender's joint positions with
# `kinema positions` of the same file (scripts/compare_positions.py). Prints the worst
# difference per file in figure heights (the largest extent of kinema's first frame, as
# tests/bvh_test.cpp measures) and exits 1 if any is over 1e-4 of the height: Blender keys
# and poses in float32, so about 1e-7 of a value is its floor.
# Not part of scripts/test.sh or CI: Blender is a 300 MB install. Without it, says so and
# exits 0. Builds the kinema target in build/ (or $KINEMA_BUILD_DIR) first.
# Usage: scripts/blender-check.sh
set -euo pipefail
if ! command -v blender >/dev/null; then
  echo "blender-check: skipped: blender not installed"
  exit 0
fi
root=$(cd "$(dirname "$0")/.." && pwd)
shared="$root/../shared/mocap"
[ -d "$shared" ] || { echo "blender-check: $shared is missing (../shared)" >&2; exit 2; }
build=${KINEMA_BUILD_DIR:-$root/build}
[ -f "$build/CMakeCache.txt" ] ||
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target kinema -j"$(nproc)" >/dev/null
kinema="$build/kinema"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The BVH files under test, each written by kinema.
"$kinema" convert "$shared/cmu/07-walk.asf" "$shared/cmu/07_05-walk.amc" -o "$work/07_05-walk.bvh"
"$kinema" convert "$shared/cmu/09-run.asf" "$shared/cmu/09_06-run.amc" -o "$work/09_06-run.bvh"
for bvh in "$shared"/bvh/*.bvh; do
  "$kinema" convert "$bvh" -o "$work/$(basename "$bvh" .bvh)-normalised.bvh"
done
"$kinema" warp "$shared/bvh/cmu_12_01-walk.bvh" --speed 0.8 -o "$work/cmu_12_01-walk-warped.bvh"

failed=0
for bvh in "$work"/*.bvh; do
  name=$(basename "$bvh" .bvh)
  "$kinema" positions "$bvh" -o "$work/$name.kinema.csv"
  if ! blender -b --factory-startup --python-exit-code 1 \
    --python "$root/scripts/blender_bvh_positions.py" -- "$bvh" "$work/$name.blender.csv" \
    >"$work/$name.blender.log" 2>&1; then
    echo "$name.bvh: Blender failed to import it:"
    sed 's/^/  /' "$work/$name.blender.log"
    failed=1
    continue
  fi
  printf '%-36s ' "$name.bvh"
  python3 "$root/scripts/compare_positions.py" "$work/$name.kinema.csv" \
    "$work/$name.blender.csv" 1e-4 || failed=1
done
if [ "$failed" -ne 0 ]; then
  echo "blender-check: FAILED (over 1e-4 of the figure height, or not imported)"
  exit 1
fi
echo "blender-check: every file within 1e-4 of the figure height"
