#!/usr/bin/env bash
# Cost check for refactors: two dsvio binaries timed on the same dataset, runs interleaved (REF,
# NEW, REF, NEW, ...) so that a change in the machine's load falls on both alike. Prints the
# median per-frame CPU time of the frame thread (frontend + estimator, and the estimator alone)
# for each binary and NEW's ratio to REF.
#
#   scripts/compare_cost.sh REF_DSVIO NEW_DSVIO DATASET [ROUNDS] [-- extra `dsvio run` flags]
# ROUNDS: runs of each binary (default 5). MODE: --mode (default dsvio). OUT: scratch folder
# (default out/compare_cost).
set -euo pipefail
ref=${1:?usage: compare_cost.sh REF_DSVIO NEW_DSVIO DATASET [ROUNDS] [-- flags]}
new=${2:?new dsvio binary}
dataset=${3:?dataset folder}
shift 3
rounds=5
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds=$1; shift; fi
[ "${1:-}" = "--" ] && shift
exec python3 - "$ref" "$new" "$dataset" "$rounds" "${MODE:-dsvio}" "${OUT:-out/compare_cost}" \
  "$@" <<'PY'
import json, os, statistics, subprocess, sys

ref, new, dataset, rounds, mode, out = sys.argv[1:7]
extra = sys.argv[7:]
os.makedirs(out, exist_ok=True)
samples = {"ref": [], "new": []}
for i in range(int(rounds)):
    for name, exe in (("ref", ref), ("new", new)):
        js = os.path.join(out, f"{name}.json")
        cmd = [exe, "run", "--dataset", dataset, "--mode", mode, "--output",
               os.path.join(out, f"{name}.tum"), "--json", js] + extra
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            sys.exit(f"compare_cost: {exe} failed: {p.stderr.strip().splitlines()[-1:]}")
        cpu = json.load(open(js))["timing_cpu_ms"]
        samples[name].append((cpu["frontend_plus_estimator"]["mean"], cpu["estimator"]["mean"]))
    print(f"compare_cost: round {i + 1}/{rounds}", file=sys.stderr)

med = {k: [statistics.median(s[j] for s in v) for j in range(2)] for k, v in samples.items()}
print(f"compare_cost: {dataset} --mode {mode} {' '.join(extra)}, {rounds} interleaved runs each")
print("| per frame (CPU, median) | REF | NEW | NEW / REF |")
print("|---|---|---|---|")
for j, label in enumerate(("frontend + estimator", "estimator alone")):
    r, n = med["ref"][j], med["new"][j]
    print(f"| {label} | {r:.3f} ms | {n:.3f} ms | {n / r:.3f} |")
PY
