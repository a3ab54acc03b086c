#!/usr/bin/env bash
# The main job on a built-in default: installs dependencies, builds dsvio (Release) and runs
# `dsvio demo`: simulate 60 s of rendered stereo + IMU along the real EuRoC MH_01 trajectory (the
# built-in 'mav' profile when ../shared is absent), run the VIO on it and evaluate it.
# usage: scripts/demo.sh [OUTPUT_DIR]   (default: out/demo)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/demo}
build=$root/build
bash "$root/scripts/install_deps.sh"
source "$root/scripts/compiler.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${dsvio_compiler[@]}" >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target dsvio
"$build/apps/dsvio" demo --output "$out"
