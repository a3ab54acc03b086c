#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/: CSV, YAML, TUM, PNG and MCAP readers) with clang, ASan and UBSan in their
# own build folder and runs each for SECONDS. A crash leaves its input in BUILD/fuzz_artifacts/
# and fails the script; make it a regression test (tests/io) and add it to fuzz/corpus/.
# usage: scripts/fuzz.sh [SECONDS] [BUILD_DIR]   (defaults: 60, build-fuzz)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build=${2:-$root/build-fuzz}
jobs=${DSVIO_JOBS:-$(nproc)}
targets=(fuzz_csv fuzz_yaml fuzz_tum fuzz_png fuzz_mcap)
if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q "DSVIO_FUZZ:BOOL=ON" "$build/CMakeCache.txt"; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=None -DDSVIO_FUZZ=ON -DDSVIO_BUILD_TESTS=OFF -DDSVIO_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
fi
cmake --build "$build" --parallel "$jobs" --target "${targets[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build/fuzz_artifacts"
# The targets run side by side (each is one process; -max_total_time is wall time), so the stage
# takes SECONDS rather than five times that on CI's 2 cores.
pids=()
for t in "${targets[@]}"; do
  corpus="$build/fuzz_corpus/${t#fuzz_}"
  mkdir -p "$corpus"
  # The first folder collects new inputs; the checked-in seeds are read only.
  "$build/fuzz/$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/fuzz_artifacts/$t-" -print_final_stats=1 \
    "$corpus" "$root/fuzz/corpus/${t#fuzz_}" >"$build/fuzz_artifacts/$t.log" 2>&1 &
  pids+=($!)
done
status=0
for i in "${!targets[@]}"; do
  t=${targets[$i]}
  if wait "${pids[$i]}"; then
    echo "fuzz: $t: $(grep -E 'stat::number_of_executed_units' "$build/fuzz_artifacts/$t.log" | awk '{print $2}') runs in ${seconds} s, no crash"
  else
    echo "fuzz: $t FAILED (see $build/fuzz_artifacts/$t.log):"
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$build/fuzz_artifacts/$t.log" | head -20
    status=1
  fi
done
exit $status
