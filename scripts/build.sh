#!/usr/bin/env bash
# Configures and builds kinema in build/ (or $KINEMA_BUILD_DIR) with the given build type.
# Usage: scripts/build.sh [Release|RelWithDebInfo|Debug]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_type=${1:-Release}
build_dir=${KINEMA_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
