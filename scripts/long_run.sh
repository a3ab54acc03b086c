#!/usr/bin/env bash
# Long run: renders a MINUTES-long sequence at low resolution with `dsvio sim` (mav
# profile), runs `dsvio run` over it and samples the process every few seconds: resident memory
# (VmRSS, VmHWM from /proc/PID/status) and poses written so far (the TUM file is flushed per
# pose). Reports peak RSS when the run reaches 5, 15 and 30 min of sequence time and the wall
# time per frame over the run (frontend + estimator + image decode), early against late.
#
# usage: scripts/long_run.sh [MINUTES] [WORK_DIR]   (defaults: 30, build-robust/long_run)
#   DSVIO: the dsvio binary (default build-robust/apps/dsvio); SCALE: --resolution-scale (0.5);
#   KEEP=1 keeps the rendered sequence for a rerun (it is reused when present).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
minutes=${1:-30}
work=${2:-$root/build-robust/long_run}
dsvio=${DSVIO:-$root/build-robust/apps/dsvio}
scale=${SCALE:-0.5}
seq="$work/seq_${minutes}min_s${scale}"
mkdir -p "$work"
if [ ! -d "$seq" ]; then
  t0=$(date +%s)
  "$dsvio" sim --output "$seq" --profile mav --duration $((minutes * 60)) --seed 7 \
    --resolution-scale "$scale" >"$work/sim.txt"
  echo "long_run: rendered $minutes min at scale $scale in $(($(date +%s) - t0)) s ($(du -sh "$seq" | cut -f1))"
fi
traj="$work/traj.txt"
samples="$work/samples.tsv"
rm -f "$traj" "$samples"
"$dsvio" run --dataset "$seq" --init groundtruth --output "$traj" --json "$work/run.json" \
  >"$work/run.txt" 2>"$work/run_stderr.txt" &
pid=$!
start_ns=$(date +%s%N)
echo -e "wall_ms\tposes\tvmrss_kb\tvmhwm_kb" >"$samples"
while kill -0 "$pid" 2>/dev/null; do
  status=$(cat /proc/$pid/status 2>/dev/null || true)
  rss=$(echo "$status" | awk '/^VmRSS:/ {print $2}')
  hwm=$(echo "$status" | awk '/^VmHWM:/ {print $2}')
  poses=0
  [ -f "$traj" ] && poses=$(wc -l <"$traj")
  [ -n "$rss" ] && echo -e "$(( ($(date +%s%N) - start_ns) / 1000000 ))\t$poses\t$rss\t$hwm" >>"$samples"
  sleep "${INTERVAL:-2}"
done
wait "$pid" || { echo "long_run: dsvio run failed:"; cat "$work/run_stderr.txt"; exit 1; }
python3 - "$samples" "$work/run.json" "$minutes" <<'PY'
import json, sys
rows = [l.split('\t') for l in open(sys.argv[1]).read().split('\n')[1:] if l]
rows = [(int(w) / 1000, int(p), int(r) / 1024, int(h) / 1024) for w, p, r, h in rows]
run = json.load(open(sys.argv[2]))
minutes = int(sys.argv[3])
fps = 20.0
print(f"long_run: {run['frames']} frames, {run['poses_written']} poses, resets {run['resets']}, "
      f"wall {run['wall_s']:.0f} s, ATE se3 {run['ate']['se3']['ate_rmse_m'] if run.get('ate') else 'n/a'}")
print(f"  peak RSS after opening the dataset (CSV parsing): {run['peak_rss_after_open_mb']:.1f} MB")
for m in sorted({5, 15, 30, minutes}):
    if m > minutes: continue
    need = m * 60 * fps
    hit = [r for r in rows if r[1] >= need - 20]  # pose count reached (20 frames of slack)
    at = hit[0] if hit else rows[-1]
    print(f"  at {m:>3} min of sequence: peak RSS (VmHWM) {at[3]:.1f} MB, RSS {at[2]:.1f} MB (wall {at[0]:.0f} s)")
# Wall time per frame in windows of 3000 frames (150 s of sequence).
print("  wall ms per frame (decode + frontend + estimator), per 3000-frame window:")
marks = []
for target in range(3000, rows[-1][1] + 1, 3000):
    hit = [r for r in rows if r[1] >= target]
    if hit: marks.append(hit[0])
prev = next((r for r in rows if r[1] > 0), rows[0])
for m in marks:
    if m[1] > prev[1]:
        print(f"    poses {prev[1]:>6}-{m[1]:>6}: {1000 * (m[0] - prev[0]) / (m[1] - prev[1]):.2f} ms")
    prev = m
t = run['timing_ms']
print(f"  whole run: frontend+estimator mean {t['frontend_plus_estimator']['mean']:.2f} ms "
      f"p99 {t['frontend_plus_estimator']['p99']:.2f} ms, decode mean {t['image_decode']['mean']:.2f} ms")
PY
[ "${KEEP:-0}" = 1 ] || rm -rf "$seq"
