#!/usr/bin/env bash
# Benchmark, not a CI test: `--mode dsvio` over whole replays of V2_01, V1_03
# and V1_03 with the right camera's gain at 1.6, each starting by itself. Per sequence: ATE se3 and
# posyaw, RPE over 10 m, rotation RMSE, ms/frame mean and p99, init time, % of frames with poses,
# resets, divergence (the suite's --details table; every figure in the JSON).
#
#   scripts/hard_euroc_bench.sh [REPLAYS] [OUT]
# REPLAYS: a folder holding the rendered replays V2_01, V1_03, V1_03_gain16 (default
# /work/meas/replays, rendered by `dsvio sim --replay ../shared/data/euroc_sensors/<seq> --seed 1
# [--photometric gain1=1.6]`); a sensor-set folder (../shared/data/euroc_sensors) works too: the
# suite then renders each replay once into OUT/work (~2 CPU-min per sequence) and reuses it.
# OUT: output folder (default out/hard_euroc).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
REPLAYS=${1:-/work/meas/replays}
OUT=${2:-out/hard_euroc}
DSVIO=${DSVIO:-$ROOT/build/apps/dsvio}
mkdir -p "$OUT/suite"
# The suite takes every sub-folder of its --replay-dir: link only the three sequences.
for s in V2_01 V1_03 V1_03_gain16; do
  [ -d "$REPLAYS/$s" ] && ln -sfn "$(cd "$REPLAYS/$s" && pwd)" "$OUT/suite/$s"
done
nice -n 5 "$DSVIO" ablation --replay-dir "$OUT/suite" --configs dsvio --details \
  --work "$OUT/work" --output-json "$OUT/hard_euroc.json" | tee "$OUT/hard_euroc.md"
