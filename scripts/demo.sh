#!/usr/bin/env bash
# The main job on the sample in data/: installs what is missing, builds (Release), and
# writes the sample's joint positions under out/demo/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh" Release
kinema="${KINEMA_BUILD_DIR:-$root/build}/kinema"
out="$root/out/demo"
mkdir -p "$out"
asf="$root/data/sample.asf"
amc="$root/data/sample.amc"

"$kinema" info "$asf" "$amc"
"$kinema" positions "$asf" "$amc" -o "$out/positions.csv"
echo
echo "demo: joint positions in $out/positions.csv"
