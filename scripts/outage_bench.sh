#!/usr/bin/env bash
# Vision-outage benchmark of the DS-VIO stage-1 couplings: OUTAGE_S (default 3) seconds
# of black frames (`dsvio corrupt`, lens cap) at each START of a EuRoC ASL sequence with ground
# truth, one outage per copy; every coupling (off, cascade, joint) runs on the clean sequence and
# on each copy (`--mode dsvio --init groundtruth`). Prints a Markdown table: ATE se3 of the whole
# run, the position drift during each outage and over as long after it, and the resets.
# Not a test (minutes of CPU). The filter runs on the IMU through an outage (no starvation reset
# unless health.max_frames_without_update is set); CONFIG=FILE passes a --config.
# usage: [COUPLINGS="off cascade joint"] [CONFIG=FILE] outage_bench.sh SEQ WORK_DIR [START_S ...]
# (default starts: 8 18 28)
set -euo pipefail
dsvio=${DSVIO:-build/apps/dsvio}
seq=${1:?sequence folder} work=${2:?work folder}
shift 2
starts=("$@")
[ ${#starts[@]} -gt 0 ] || starts=(8 18 28)
dur=${OUTAGE_S:-3}
cfg=()
[ -z "${CONFIG:-}" ] || cfg=(--config "$CONFIG")
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
gt="$seq/mav0/state_groundtruth_estimate0/data.csv"
first=$(grep -v '^#' "$seq/mav0/cam0/data.csv" | head -1 | cut -d, -f1)
for t in "${starts[@]}"; do
  [ -d "$work/black_$t" ] || "$dsvio" corrupt --dataset "$seq" --output "$work/black_$t" \
    --faults "black@$t:$dur" > /dev/null
done
json_field() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
echo "| coupling | clean ATE [m] | $(for t in "${starts[@]}"; do printf 'black@%s: ATE / drift during / after [m] / resets | ' "$t"; done)"
echo "|---|---|$(for t in "${starts[@]}"; do printf -- '---|'; done)"
for a in ${COUPLINGS:-off cascade joint}; do
  "$dsvio" run --dataset "$seq" --mode dsvio --attitude "$a" --init groundtruth "${cfg[@]}" \
    --output "$work/${a}_clean.txt" --json "$work/${a}_clean.json" > /dev/null 2>&1
  row="| $a | $(json_field "$work/${a}_clean.json" "'%.4f' % j['ate']['se3']['ate_rmse_m']") |"
  for t in "${starts[@]}"; do
    "$dsvio" run --dataset "$work/black_$t" --mode dsvio --attitude "$a" --init groundtruth \
      "${cfg[@]}" --output "$work/${a}_$t.txt" --json "$work/${a}_$t.json" > /dev/null 2>&1
    ate=$(json_field "$work/${a}_$t.json" "'%.4f' % j['ate']['se3']['ate_rmse_m']")
    resets=$(json_field "$work/${a}_$t.json" "j['resets']")
    read -r _ during after < <(python3 "$here/outage_drift.py" "$gt" "$first" "$dur" \
      "$work/${a}_$t.txt" "$t")
    row+=" $ate / $during / $after / $resets |"
  done
  echo "$row"
done
