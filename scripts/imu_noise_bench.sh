#!/usr/bin/env bash
# IMU noise from the data (estimator/imu_noise_meter.hpp): `dsvio run --mode dsvio` with
# --imu-noise datasheet and measured over the whole real-IMU replays and the real MH_01 clip; prints
# ATE se3 (rotation RMSE), ATE posyaw and the per-frame CPU cost of each run.
#
#   imu_noise_bench.sh [REPLAYS_DIR] [OUT_DIR] [CLIP_DIR]
#     REPLAYS_DIR  holds V2_01 and V1_03 (default /work/meas/replays; missing folders are skipped)
#     OUT_DIR      per-run JSON, TUM and logs (default /work/meas/imunoise/bench)
#     CLIP_DIR     default build/test_data/euroc/MH_01_easy_0to10s
#   DSVIO=path     the binary (default build/apps/dsvio); NICE=n (default 5). Runs go one at a time.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
replays=${1:-/work/meas/replays}
out=${2:-/work/meas/imunoise/bench}
clip=${3:-$repo/build/test_data/euroc/MH_01_easy_0to10s}
dsvio=${DSVIO:-$repo/build/apps/dsvio}
mkdir -p "$out"
for seq in "$replays/V2_01" "$replays/V1_03" "$clip"; do
  [ -d "$seq/mav0" ] || { echo "skip $seq (no mav0/)"; continue; }
  for noise in datasheet measured; do
    name=$(basename "$seq")_$noise
    nice -n "${NICE:-5}" "$dsvio" run --dataset "$seq" --mode dsvio --imu-noise "$noise" \
      --json "$out/$name.json" -o "$out/$name.tum" > "$out/$name.log" 2>&1 || echo "$name failed"
    python3 - "$out/$name.json" "$name" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
a, c = d["ate"], d["timing_cpu_ms"]["frontend_plus_estimator"]
print(f"{sys.argv[2]:34s} ATE se3 {a['se3']['ate_rmse_m']:.4f} m (rot {a['se3'].get('rot_rmse_deg', float('nan')):.2f} deg)"
      f"  posyaw {a['posyaw']['ate_rmse_m']:.4f} m  cpu/frame {c['mean']:.2f} ms (p99 {c['p99']:.2f})")
PY
  done
done
