#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, CLI, CMU reference, golden).
# KINEMA_UPDATE_GOLDEN=1 scripts/test.sh rewrites the golden images on purpose.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh" Release
cd "${KINEMA_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j"$(nproc)"
