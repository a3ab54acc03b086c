#!/usr/bin/env bash
# Behaviour check for refactors: two dsvio binaries must write bit-identical trajectories on the
# real MH_01 clip, a replay of real V2_01 sensors and a rendered sequence, for every --mode, each
# with its own start and from the ground truth (smsckf's static start waits for a still rig), and
# with the optional states on: online calibration, SLAM landmarks.
#
#   scripts/same_trajectories.sh REF_DSVIO NEW_DSVIO [WORK]
# REF_DSVIO: the binary before the change (e.g. a build of the previous commit), NEW_DSVIO after.
# WORK: scratch folder (default out/same_trajectories); the data it renders there is reused.
# Exit 0 when every trajectory matches byte for byte; 1 and the differing runs otherwise.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
REF=${1:?reference dsvio binary}
NEW=${2:?new dsvio binary}
WORK=${3:-out/same_trajectories}
SHARED=${DSVIO_SHARED_DATA_DIR:-$ROOT/../shared/data}
mkdir -p "$WORK/data"

clip="$WORK/data/MH_01_easy_0to10s"
if [ ! -f "$clip/.complete" ]; then
  bash "$SHARED/unpack.sh" "$SHARED/euroc/MH_01_easy_0to10s" "$clip" >/dev/null
  touch "$clip/.complete"
fi
replay="$WORK/data/V2_01_replay"
if [ ! -f "$replay/.complete" ]; then
  "$REF" sim --replay "$SHARED/euroc_sensors/V2_01_easy" --start 5 --duration 20 --seed 1 \
    --output "$replay" >/dev/null 2>&1
  touch "$replay/.complete"
fi
render="$WORK/data/MH_01_render"
if [ ! -f "$render/.complete" ]; then
  "$REF" sim --trajectory "$SHARED/trajectories/euroc_MH_01_easy.txt" --duration 20 --seed 3 \
    --output "$render" >/dev/null 2>&1
  touch "$render/.complete"
fi

printf 'estimator:\n  slam_features: 25\n' >"$WORK/slam.yaml"
runs=(
  "smsckf|--mode smsckf" "dsvio|--mode dsvio" "paper|--mode paper"
  "smsckf_gt|--mode smsckf --init groundtruth" "dsvio_gt|--mode dsvio --init groundtruth"
  "paper_gt|--mode paper --init groundtruth"
  "calib_gt|--mode dsvio --init groundtruth --online-calib all"
  "slam_gt|--mode dsvio --init groundtruth --config $WORK/slam.yaml"
)
failed=0
for data in "$clip" "$replay" "$render"; do
  for run in "${runs[@]}"; do
    name="$(basename "$data")_${run%%|*}"
    read -r -a flags <<<"${run#*|}"
    for which in ref new; do
      bin=$REF
      [ "$which" = new ] && bin=$NEW
      "$bin" run --dataset "$data" "${flags[@]}" --output "$WORK/$name.$which.txt" >/dev/null 2>&1
    done
    if cmp -s "$WORK/$name.ref.txt" "$WORK/$name.new.txt"; then
      echo "same      $name ($(wc -l <"$WORK/$name.new.txt") poses)"
    else
      echo "DIFFERENT $name"
      failed=1
    fi
  done
done
exit $failed
