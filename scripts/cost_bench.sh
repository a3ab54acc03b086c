#!/usr/bin/env bash
# Cost of `dsvio run` on one dataset (docs/cost.md): frontend + estimator per frame (mean, p99,
# max and their ratio to the mean), the whole run's wall and CPU time, peak RSS, and what the bare
# process costs (`dsvio --help`: shared libraries mapped, peak RSS).
#
# Each figure is the median of REPEATS runs. Per-frame figures are given twice: the frame thread's
# CPU time (what the work costs; the one to trust on a shared, loaded machine) and wall time (what
# a live system sees; inflated by preemption under load). The TUM files of all runs must be
# identical (checked: a run that differs is reported).
#
# usage: scripts/cost_bench.sh DATASET [REPEATS] [-- extra `dsvio run` flags]
#   DSVIO: the dsvio binary (default build/apps/dsvio); MODE: --mode (default dsvio);
#   OUT: work folder (default build/cost_bench); JSON=FILE also writes the medians as JSON.
# example: scripts/cost_bench.sh build/test_data/euroc/MH_01_easy_0to10s 3
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dataset=${1:?usage: cost_bench.sh DATASET [REPEATS] [-- dsvio run flags]}
shift
repeats=3
if [ $# -gt 0 ] && [ "$1" != "--" ]; then repeats=$1; shift; fi
[ "${1:-}" = "--" ] && shift
exec python3 - "${DSVIO:-$root/build/apps/dsvio}" "$dataset" "$repeats" "${MODE:-dsvio}" \
  "${OUT:-$root/build/cost_bench}" "${JSON:-}" "$@" <<'PY'
import hashlib, json, os, resource, statistics, subprocess, sys, time

dsvio, dataset, repeats, mode, out, json_out = sys.argv[1:7]
extra = sys.argv[7:]
repeats = int(repeats)
os.makedirs(out, exist_ok=True)


def child_usage():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def bare_process():
    """Shared libraries the loader maps for the binary (ldd) and peak RSS of `dsvio --help`."""
    p = subprocess.Popen([dsvio, "--help"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, _, ru = os.wait4(p.pid, 0)
    ldd = subprocess.run(["ldd", dsvio], stdout=subprocess.PIPE, text=True).stdout
    libs = [l for l in ldd.splitlines() if ".so" in l and "linux-vdso" not in l]
    return len(libs), ru.ru_maxrss / 1024.0


runs = []
for i in range(repeats):
    js = os.path.join(out, f"run{i}.json")
    traj = os.path.join(out, f"traj{i}.txt")
    cmd = [dsvio, "run", "--dataset", dataset, "--mode", mode, "--output", traj, "--json", js] + extra
    c0, t0 = child_usage(), time.monotonic()
    with open(os.path.join(out, f"run{i}.stderr"), "w+") as err:
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, ru = os.wait4(p.pid, 0)
        wall, cpu = time.monotonic() - t0, child_usage() - c0
        if os.waitstatus_to_exitcode(status) != 0:
            err.seek(0)
            sys.exit(f"cost_bench: {' '.join(cmd)} failed:\n{err.read()}")
    j = json.load(open(js))
    j["_wall"], j["_cpu"] = wall, cpu
    j["_maxrss_mb"] = ru.ru_maxrss / 1024.0  # the whole process, the ATE evaluation included
    j["_md5"] = hashlib.md5(open(traj, "rb").read()).hexdigest()
    runs.append(j)

NAN = float("nan")
med = lambda f: statistics.median(f(r) for r in runs)
# Older binaries have no CPU timing or decode wait: those figures are nan.
cpu_of = lambda r, stage, k: r.get("timing_cpu_ms", {}).get(stage, {}).get(k, NAN)
cpu = lambda k: med(lambda r: cpu_of(r, "frontend_plus_estimator", k))
wall = lambda k: med(lambda r: r["timing_ms"]["frontend_plus_estimator"][k])
libs, help_rss = bare_process()
ate = runs[0]["ate"]["se3"]["ate_rmse_m"] if runs[0].get("ate") else float("nan")
res = {
    "dataset": dataset, "mode": mode, "flags": extra, "repeats": repeats,
    "frames": runs[0]["frames"], "poses": runs[0]["poses_written"],
    "cpu_mean_ms": cpu("mean"), "cpu_p99_ms": cpu("p99"), "cpu_max_ms": cpu("max"),
    "cpu_frontend_mean_ms": med(lambda r: cpu_of(r, "frontend", "mean")),
    "cpu_estimator_mean_ms": med(lambda r: cpu_of(r, "estimator", "mean")),
    "cpu_estimator_p99_ms": med(lambda r: cpu_of(r, "estimator", "p99")),
    "cpu_estimator_max_ms": med(lambda r: cpu_of(r, "estimator", "max")),
    "wall_mean_ms": wall("mean"), "wall_p99_ms": wall("p99"), "wall_max_ms": wall("max"),
    "decode_wall_mean_ms": med(lambda r: r["timing_ms"]["image_decode"]["mean"]),
    "decode_wait_mean_ms": med(lambda r: r["timing_ms"].get("image_wait", r["timing_ms"]["image_decode"])["mean"]),
    "run_wall_s": med(lambda r: r["_wall"]), "run_cpu_s": med(lambda r: r["_cpu"]),
    "peak_rss_mb": med(lambda r: r["peak_rss_mb"]),
    "process_peak_rss_mb": med(lambda r: r["_maxrss_mb"]),
    "peak_rss_after_open_mb": med(lambda r: r["peak_rss_after_open_mb"]),
    "run_shared_libraries": runs[0].get("shared_libraries_mapped", "n/a"),
    "help_shared_libraries": libs, "help_peak_rss_mb": help_rss,
    "ate_se3_m": ate, "identical_trajectories": len({r["_md5"] for r in runs}) == 1,
}
r = res
print(f"cost_bench: {dataset} --mode {mode} {' '.join(extra)}: {r['frames']} frames, "
      f"{r['poses']} poses, median of {repeats} runs, ATE se3 {ate:.4f} m, "
      f"trajectories {'identical' if r['identical_trajectories'] else 'DIFFER'}")
print("| figure | CPU (frame thread) | wall |")
print("|---|---|---|")
print(f"| frontend + estimator per frame, mean | {r['cpu_mean_ms']:.2f} ms "
      f"(frontend {r['cpu_frontend_mean_ms']:.2f}, estimator {r['cpu_estimator_mean_ms']:.2f}) "
      f"| {r['wall_mean_ms']:.2f} ms |")
print(f"| p99 per frame (ratio to mean) | {r['cpu_p99_ms']:.2f} ms ({r['cpu_p99_ms'] / r['cpu_mean_ms']:.2f}x) "
      f"| {r['wall_p99_ms']:.2f} ms ({r['wall_p99_ms'] / r['wall_mean_ms']:.2f}x) |")
print(f"| max per frame (ratio to mean) | {r['cpu_max_ms']:.2f} ms ({r['cpu_max_ms'] / r['cpu_mean_ms']:.2f}x) "
      f"| {r['wall_max_ms']:.2f} ms ({r['wall_max_ms'] / r['wall_mean_ms']:.2f}x) |")
print(f"| estimator alone: mean / p99 / max | {r['cpu_estimator_mean_ms']:.2f} / "
      f"{r['cpu_estimator_p99_ms']:.2f} / {r['cpu_estimator_max_ms']:.2f} ms | |")
print(f"| image decode per stereo pair: decode / frame thread waiting for it | | "
      f"{r['decode_wall_mean_ms']:.2f} / {r['decode_wait_mean_ms']:.2f} ms |")
print(f"| whole `dsvio run` | {r['run_cpu_s']:.2f} s (all threads) | {r['run_wall_s']:.2f} s |")
print(f"| peak RSS (after opening the dataset) | {r['peak_rss_mb']:.1f} MB ({r['peak_rss_after_open_mb']:.1f} MB) | |")
print(f"| peak RSS of the process, ATE evaluation included | {r['process_peak_rss_mb']:.1f} MB | |")
print(f"| `dsvio --help`: shared libraries, peak RSS | {r['help_shared_libraries']} libs, "
      f"{r['help_peak_rss_mb']:.1f} MB | |")
print(f"| shared libraries mapped at the end of the run | {r['run_shared_libraries']} | |")
if json_out:
    with open(json_out, "w") as f:
        json.dump(res, f, indent=2)
PY
