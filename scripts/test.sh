#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, CLI, CMU reference, golden).
# KINEMA_UPDATE_GOLDEN=1 scripts/test.sh rewrites the golden images on purpose.
# Then, on CI or when KINEMA_SANITIZE is set (e.g. address,undefined), the same suite again,
# built with those sanitizers: any report fails the run. The normal suite comes first, so
# that a plain failure is reported fast.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh" Release
(cd "${KINEMA_BUILD_DIR:-$root/build}" && ctest --output-on-failure -j"$(nproc)")

sanitize=${KINEMA_SANITIZE:-}
[ -z "$sanitize" ] && [ -n "${CI:-}" ] && sanitize=address,undefined
if [ -n "$sanitize" ]; then
  echo "test: the suite again with -fsanitize=$sanitize"
  build=$root/build-sanitize
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINEMA_SANITIZE="$sanitize" \
    -DKINEMA_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)"
  # Mesa's libOSMesa leaks a few hundred bytes per context inside itself; that one leak,
  # and nothing else, is suppressed (tests/sanitizer/lsan.supp says which).
  export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0"
  export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  (cd "$build" && ctest --output-on-failure -j"$(nproc)")
fi
