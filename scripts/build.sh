#!/usr/bin/env bash
# Configures and builds kinema in build/ (or $KINEMA_BUILD_DIR) with the given build type.
# Usage: scripts/build.sh [Release|RelWithDebInfo|Debug]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_type=${1:-Release}
build_dir=${KINEMA_BUILD_DIR:-$root/build}
# KINEMA_CMAKE_FLAGS: more -D options for the configure step (scripts/test.sh sets
# -DKINEMA_WARNINGS_AS_ERRORS=ON on CI).
# shellcheck disable=SC2086
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" ${KINEMA_CMAKE_FLAGS:-} >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
