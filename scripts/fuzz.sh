#!/usr/bin/env bash
# Builds the libFuzzer targets in tests/fuzz with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer, and runs each for SECONDS (default 60), seeded from
# tests/fuzz/corpus, data/ and ../shared/mocap. A finding stops with the input saved under
# build-fuzz/findings/TARGET/: add it to tests/fuzz/regressions/TARGET/ with the fix, so
# that ctest replays it from then on. Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(asf amc bvh options csv png)

"$root/scripts/bootstrap.sh"
missing=()
for p in clang libclang-rt-14-dev; do
  [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=(); [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -q && "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build=${KINEMA_FUZZ_BUILD_DIR:-$root/build-fuzz}
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKINEMA_BUILD_FUZZ=ON -DKINEMA_BUILD_TESTS=OFF -DKINEMA_BUILD_BENCH=OFF \
  -DKINEMA_SANITIZE=address,undefined >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/%/_fuzz}"

shared="$root/../shared/mocap"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  mkdir -p "$corpus" "$findings"
  seeds=("$root/tests/fuzz/corpus/$target" "$root/tests/fuzz/regressions/$target")
  case $target in
    asf) seeds+=("$root/data/sample.asf"); [ -d "$shared/cmu" ] && seeds+=("$shared/cmu/07-walk.asf" "$shared/cmu/09-run.asf") ;;
    amc) seeds+=("$root/data/sample.amc") ;;
    bvh) [ -d "$shared/bvh" ] && seeds+=("$shared/bvh/mixed_orders.bvh" "$shared/bvh/rotation_first_root.bvh") ;;
  esac
  # libFuzzer takes seed directories, not files: copy loose files into the corpus.
  dirs=()
  for s in "${seeds[@]}"; do
    if [ -d "$s" ]; then dirs+=("$s"); elif [ -f "$s" ]; then cp "$s" "$corpus/"; fi
  done
  echo "fuzz: $target for $seconds s"
  log="$build/$target.log"
  if "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -max_len=65536 \
      -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$findings/" \
      "$corpus" "${dirs[@]}" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz: $target: no finding in $seconds s, $runs executions (log: $log)"
  else
    status=1
    echo "fuzz: $target: FINDING, input saved in $findings/ (log: $log)"
    grep -m5 -E 'ERROR|SUMMARY|runtime error|deadly signal' "$log" || true
  fi
done
exit $status
