#!/usr/bin/env bash
# The main job on a built-in default: installs dependencies, builds dsvio (Release) and runs it.
# usage: scripts/demo.sh [OUTPUT_DIR]   (default: out/demo)
#
# Until the estimator lands this shows what exists: simulate a rendered stereo + IMU sequence along a
# real EuRoC trajectory, inspect it with `dsvio info`, and measure with `dsvio eval` how closely the
# simulator's ground truth (the fitted spline) follows the recorded mocap trajectory.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/demo}
build=$root/build
bash "$root/scripts/install_deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target dsvio
dsvio=$build/apps/dsvio
mkdir -p "$out"

traj=$root/../shared/data/trajectories/euroc_MH_01_easy.txt
if [ -f "$traj" ]; then
  "$dsvio" sim --output "$out/sim" --trajectory "$traj" --duration 20 --seed 1 --overwrite
else
  echo "demo: $traj not found; simulating the built-in 'mav' profile instead"
  "$dsvio" sim --output "$out/sim" --profile mav --duration 20 --seed 1 --overwrite
fi
"$dsvio" info --dataset "$out/sim"
if [ -f "$traj" ]; then
  echo
  echo "Simulated ground truth (spline fit) against the recorded EuRoC MH_01 trajectory:"
  "$dsvio" eval --groundtruth "$out/sim/mav0/state_groundtruth_estimate0/data.csv" \
    --estimate "$traj" --align none --json "$out/spline_fit_eval.json" --plot "$out/spline_fit_eval.svg"
fi
echo
echo "demo: sequence in $out/sim, evaluation in $out (open the .svg in a browser)"
