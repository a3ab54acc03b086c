#!/usr/bin/env bash
# DS-VIO's additions and online calibration on real IMU data: runs `dsvio run`
# over whole-sequence real-IMU replays and the real MH_01 clip, then prints the tables
# (scripts/real_imu_tables.py).
#
#   real_imu_bench.sh [REPLAYS_DIR] [OUT_DIR] [CLIP_DIR]
#     REPLAYS_DIR  holds V2_01, V1_03 (exact-ish calibration) and V2_01_fault, V1_03_fault
#                  (`dsvio sim --replay ... --timeshift-ms 8 --extrinsic-error 0.5,5`);
#                  default /work/meas/replays. Missing folders are skipped.
#     OUT_DIR      per-run JSON, TUM and logs, and tables.md; default /work/meas/ablation
#     CLIP_DIR     the real clip; default build/test_data/euroc/MH_01_easy_0to10s
#   DSVIO=path     the binary (default build/apps/dsvio); NICE=n (default 5).
#
# Runs whose JSON exists are not repeated (delete it to re-run). Runs go one at a time.
# Tables: coupling (--attitude off|cascade|joint), clone policy (keyframe|smsckf), online
# calibration on the faulted replays (none|time|extrinsics|all) against the un-faulted replay, and
# the cost of each calibration mode on the un-faulted replays. Every run is `--mode dsvio` with its
# own initialization plus the one flag under test.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
replays=${1:-/work/meas/replays}
out=${2:-/work/meas/ablation}
clip=${3:-$repo/build/test_data/euroc/MH_01_easy_0to10s}
dsvio=${DSVIO:-$repo/build/apps/dsvio}
nice_level=${NICE:-5}
mkdir -p "$out/runs"

run() {  # run NAME DATASET FLAGS...
  local name=$1 dataset=$2
  shift 2
  local json="$out/runs/$name.json"
  [ -f "$json" ] && return 0
  if [ ! -d "$dataset/mav0" ]; then
    echo "skip $name: $dataset not found" >&2
    return 0
  fi
  echo "run $name: dsvio run --dataset $dataset --mode dsvio $*" >&2
  if nice -n "$nice_level" "$dsvio" run --dataset "$dataset" --mode dsvio "$@" \
    --output "$out/runs/$name.txt" --json "$json.partial" >"$out/runs/$name.log" 2>&1; then
    mv "$json.partial" "$json"
  else
    echo "run $name failed (see $out/runs/$name.log)" >&2
    rm -f "$json.partial"
  fi
}

# The real clip with the same fault injected into its calibration (the clip has no renderer truth:
# the truth is its own calibration).
clip_fault=$out/data/MH_01_clip_fault
if [ -d "$clip/mav0" ] && [ ! -d "$clip_fault/mav0" ]; then
  mkdir -p "$out/data"
  python3 "$here/perturb_calibration.py" "$clip" "$clip_fault" --timeshift-ms 8 \
    --rotation-deg 0.5 --translation-mm 5 >"$out/data/MH_01_clip_fault.truth.txt"
fi

declare -A data=([V2_01]=$replays/V2_01 [V1_03]=$replays/V1_03 [MH01clip]=$clip)
declare -A fault=([V2_01]=$replays/V2_01_fault [V1_03]=$replays/V1_03_fault
  [MH01clip]=$clip_fault)
for seq in V2_01 MH01clip V1_03; do
  d=${data[$seq]}
  for a in off cascade joint; do run "${seq}_att_${a}" "$d" --attitude "$a"; done
  run "${seq}_pol_smsckf" "$d" --clone-policy smsckf
  for c in time extrinsics time_extrinsics; do run "${seq}_calib_${c}" "$d" --online-calib "$c"; done
  f=${fault[$seq]}
  for c in none time extrinsics time_extrinsics; do
    run "${seq}_fault_calib_${c}" "$f" --online-calib "$c" --calib-log "$out/runs/${seq}_fault_calib_${c}.csv"
  done
done

python3 "$here/real_imu_tables.py" --runs "$out/runs" --replays "$replays" \
  --clip "$clip" | tee "$out/tables.md"
