#!/usr/bin/env bash
# Benchmark, not a CI test: the real clip against its replays (real IMU and stamps,
# rendered images) on several seeds, by `dsvio track` and `dsvio run --mode dsvio` (own init).
# Prints one row per figure: real, each seed, and the range of rendered / real. The epipolar error
# is also split into its smooth field (calibration) and per-match part (frontend/epipolar_field).
#
#   scripts/realism_bench.sh [CLIP] [OUT] [SEEDS...]
# CLIP: a real EuRoC clip with images (default build/test_data/euroc/MH_01_easy_0to10s).
# OUT: output folder (default out/realism). SEEDS: default 1 2 3 4 5 6.
# SIM_ARGS: extra `dsvio sim` flags (e.g. "--clean", or "--replay-knots 0.05" for a clip whose
# ground truth is sparse). Renders are reused when OUT/s<seed>/mav0
# exists (delete OUT after a change of the look). DSVIO=path: the binary.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CLIP=${1:-$ROOT/build/test_data/euroc/MH_01_easy_0to10s}
OUT=${2:-out/realism}
shift $(($# > 2 ? 2 : $#))
SEEDS=("$@")
[ ${#SEEDS[@]} -gt 0 ] || SEEDS=(1 2 3 4 5 6)
DSVIO=${DSVIO:-$ROOT/build/apps/dsvio}
mkdir -p "$OUT"

measure() { # name dataset
  "$DSVIO" track --dataset "$2" --json "$OUT/$1.track.json" >/dev/null
  "$DSVIO" run --dataset "$2" --mode dsvio --output "$OUT/$1.txt" --json "$OUT/$1.run.json" \
    >/dev/null 2>&1
}

measure real "$CLIP"
names=(real)
for s in "${SEEDS[@]}"; do
  if [ ! -d "$OUT/s$s/mav0" ]; then
    # shellcheck disable=SC2086
    "$DSVIO" sim --replay "$CLIP" --output "$OUT/s$s" --seed "$s" ${SIM_ARGS:-} \
      >"$OUT/s$s.sim.log" 2>&1 || { tail -n 1 "$OUT/s$s.sim.log" >&2; exit 1; }
  fi
  measure "s$s" "$OUT/s$s"
  names+=("s$s")
done

python3 - "$OUT" "${names[@]}" <<'EOF'
import json, sys
out, names = sys.argv[1], sys.argv[2:]
def fig(n):
    t = json.load(open(f"{out}/{n}.track.json")); r = json.load(open(f"{out}/{n}.run.json"))
    s = t["scoring"]
    # Tracks of one frame are not scored, so they are the total minus the buckets and failures.
    buckets = s["by_track_length"]
    one = s["tracks_total"] - sum(b["tracks"] for b in buckets) - s["tracks_failed"]
    short = one + sum(b["tracks"] for b in buckets if 0 < b["max_frames"] <= 10)
    return {"features per frame (median)": t["features_per_frame"]["median"],
            "track length (median, frames)": t["track_length"]["median"],
            "track length (mean, frames)": t["track_length"]["mean"],
            "  tracks ending within 10 frames (share)": short / s["tracks_total"],
            "stereo match rate": t["stereo_match_rate"],
            "epipolar error (median, px)": s["epipolar_median_px"],
            "  of it: smooth field, rms (px)": s["epipolar_field_rms_px"],
            "  of it: per match, median (px)": s["epipolar_per_match_median_px"],
            "reprojection vs ground truth (median, px)": s["reprojection_median_px"],
            "ATE, own init (m)": r["ate"]["se3"]["ate_rmse_m"]}
figs = {n: fig(n) for n in names}
print("| figure | " + " | ".join(names) + " | rendered / real |")
print("|---" * (len(names) + 2) + "|")
for k in figs["real"]:
    real = figs["real"][k]
    ratios = [figs[n][k] / real for n in names[1:]]
    cells = " | ".join(f"{figs[n][k]:.4g}" for n in names)
    print(f"| {k} | {cells} | {min(ratios):.2f}–{max(ratios):.2f} |")
EOF
