#!/usr/bin/env bash
# Installs the Debian packages kinema needs to build, test and run, when any is missing.
# Quick when everything is present: one dpkg query, no apt-get.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  clang-format-14  # scripts/test.sh refuses code that .clang-format would change
  libeigen3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libopenimageio-dev fonts-dejavu-core
  libegl-dev libegl-mesa0  # the EGL backend: glvnd's libEGL and Mesa's surfaceless llvmpipe
  libdeflate-dev
  libfreetype-dev  # text in frames, strips and plots (src/text_drawing.cpp)
  libcsv-dev  # kinema batch reads its CSV manifests with libcsv
  libpng-dev python3-pil  # tests/png_test.cpp decodes kinema's PNGs with libpng and Pillow
  libisal-dev  # PNG level 1 (src/image/png.cpp; optional there, libdeflate otherwise)
  libspng-dev  # kinema diff decodes PNGs with libspng (png.h, decode_png)
  time  # scripts/bench.sh measures peak memory with /usr/bin/time
  ccache  # scripts/build.sh: the one-backend builds and rebuilds compile little again
  # tests/compare_test.cpp: JUnit reports against tests/junit/junit.xsd and read by a JUnit
  # consumer; the HTML report in a real browser (headless)
  libxml2-utils python3-junitparser chromium
  # Video output (src/render/video.cpp); ffmpeg's ffprobe checks it in tests/video_test.cpp
  libavformat-dev libavcodec-dev libavfilter-dev libswscale-dev libswresample-dev libavutil-dev ffmpeg
  # The Python module (python/) for Debian's /usr/bin/python3, and its tests (tests/python)
  pybind11-dev python3-dev python3-numpy python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "bootstrap: installing ${missing[*]}" >&2
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "bootstrap: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
