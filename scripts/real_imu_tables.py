#!/usr/bin/env python3
"""Markdown tables from the runs of scripts/real_imu_bench.sh.

  real_imu_tables.py --runs DIR --replays DIR [--clip-truth CLIP]

Each run is DIR/<seq>_<what>.json (`dsvio run --json`). Figures: ATE RMSE (se3) [m]; ms/frame =
mean frontend + estimator CPU time of the frame thread (timing_cpu_ms, steadier than wall time on
a shared machine); calibration errors against the renderer's truth (simulation.txt of the replay:
true_T_C0toI, timeshift_cam_imu_true_ms) or, for the clip, perturb_calibration.py's truth file.
Rotation / translation error: angle and norm of T_true^-1 T_est (T = T_C0toI: the camera position
in the IMU frame), the measure simulation.txt writes for the injected error.
"""
import argparse
import json
import math
import os
import re

SEQS = [("V2_01", "V2_01"), ("MH01clip", "MH_01 real clip"), ("V1_03", "V1_03 (held out)")]


def load(runs, name):
    p = os.path.join(runs, name + ".json")
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


def ate(d):
    try:
        return d["ate"]["se3"]["ate_rmse_m"]
    except (KeyError, TypeError):
        return None


def ms(d):
    return d["timing_cpu_ms"]["frontend_plus_estimator"]["mean"] if d else None


def f4(v):
    return "n/a" if v is None else f"{v:.4f}"


def ratio(a, b):
    return "n/a" if a is None or b is None or b == 0 else f"{a / b:.2f}"


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(len(B))) for j in range(len(B[0]))]
            for i in range(len(A))]


def inverse(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def rows4(v):
    return [list(v[0:4]), list(v[4:8]), list(v[8:12]),
            list(v[12:16]) if len(v) >= 16 else [0.0, 0.0, 0.0, 1.0]]


def error(T_true, T_est):
    E = matmul(inverse(T_true), T_est)
    c = max(-1.0, min(1.0, (E[0][0] + E[1][1] + E[2][2] - 1.0) / 2.0))
    return math.degrees(math.acos(c)), 1e3 * math.sqrt(sum(E[i][3] ** 2 for i in range(3)))


def replay_truth(folder):
    """(timeshift_s, T_C0toI) from a replay's simulation.txt."""
    p = os.path.join(folder, "simulation.txt")
    if not os.path.exists(p):
        return None
    text = open(p).read()
    shift = float(re.search(r"timeshift_cam_imu_true_ms:\s*(\S+)", text).group(1)) * 1e-3
    v = [float(x) for x in re.search(r"true_T_C0toI:([^\n]*)", text).group(1).split()]
    return shift, rows4(v)


def clip_truth(truth_file):
    if not os.path.exists(truth_file):
        return None
    text = open(truth_file).read()
    shift = float(re.search(r"timeshift_cam_imu_s\s+(\S+)", text).group(1))
    v = [float(x) for x in re.search(r"cam0 T_cam_imu([^\n]*)", text).group(1).split()]
    return shift, inverse(rows4(v))


def calib_errors(d, truth):
    """(time shift ms, its error ms, rotation error deg, translation error mm, sigmas)."""
    c = d["calibration"]
    T_est = inverse(rows4(c["cam0"]["T_cam_imu"]))
    rot, trans = error(truth[1], T_est)
    shift = c["timeshift_cam_imu_s"]
    sig_t = c.get("timeshift_cam_imu_std_s", 0.0) * 1e3
    sig_r = max(c["cam0"].get("rotation_std_deg", [0.0]))
    sig_p = 1e3 * max(c["cam0"].get("translation_std_m", [0.0]))
    return 1e3 * shift, 1e3 * (shift - truth[0]), rot, trans, sig_t, sig_r, sig_p


def table_coupling(runs):
    print("### Stage-1 coupling (`--mode dsvio --attitude X`, own init)\n")
    print("| sequence | off | cascade | joint | cascade / off | joint / off | resets off/cascade/joint |")
    print("|---|---|---|---|---|---|---|")
    for key, label in SEQS:
        d = {a: load(runs, f"{key}_att_{a}") for a in ("off", "cascade", "joint")}
        if not any(d.values()):
            continue
        a = {k: ate(v) for k, v in d.items()}
        res = "/".join(str(v["resets"]) if v else "-" for v in d.values())
        print(f"| {label} | {f4(a['off'])} | {f4(a['cascade'])} | {f4(a['joint'])} | "
              f"{ratio(a['cascade'], a['off'])} | {ratio(a['joint'], a['off'])} | {res} |")
    print()


def motion_stats(folder):
    """(mean speed m/s, mean |gyro| deg/s) from a EuRoC folder's ground truth and IMU."""
    if not folder or not os.path.isdir(os.path.join(folder, "mav0")):
        return None

    def rows(path):
        with open(path) as f:
            return [[float(x) for x in ln.split(",")] for ln in f if ln[0] != "#" and ln.strip()]

    gt = rows(os.path.join(folder, "mav0", "state_groundtruth_estimate0", "data.csv"))
    imu = rows(os.path.join(folder, "mav0", "imu0", "data.csv"))
    if len(gt[0]) >= 11:
        speed = sum(math.sqrt(r[8] ** 2 + r[9] ** 2 + r[10] ** 2) for r in gt) / len(gt)
    else:
        dist = sum(math.dist(a[1:4], b[1:4]) for a, b in zip(gt, gt[1:]))
        speed = dist / ((gt[-1][0] - gt[0][0]) * 1e-9)
    rate = sum(math.sqrt(r[1] ** 2 + r[2] ** 2 + r[3] ** 2) for r in imu) / len(imu)
    return speed, math.degrees(rate)


def table_policy(runs, folders):
    print("### Clone policy (`--mode dsvio --clone-policy X`, attitude off, own init)\n")
    print("| sequence | ATE keyframe | ATE smsckf | keyframe / smsckf | ms/frame keyframe | "
          "ms/frame smsckf | features used per update kf/smsckf | mean speed [m/s] | "
          "mean rate [°/s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key, label in SEQS:
        kf, sm = load(runs, f"{key}_att_off"), load(runs, f"{key}_pol_smsckf")
        if not kf or not sm:
            continue

        def fpu(d):
            e = d["estimator"]
            return e["features_used"] / max(1, e["updates"])

        m = motion_stats(folders.get(key))
        mo = f"{m[0]:.2f} | {m[1]:.1f}" if m else "n/a | n/a"
        print(f"| {label} | {f4(ate(kf))} | {f4(ate(sm))} | {ratio(ate(kf), ate(sm))} | "
              f"{ms(kf):.2f} | {ms(sm):.2f} | {fpu(kf):.1f}/{fpu(sm):.1f} | {mo} |")
    print()


def table_calib_fault(runs, truths):
    print("### Online calibration on the faulted data (+8 ms, 0.5°, 5 mm; `--mode dsvio "
          "--online-calib X`)\n")
    print("ATE ratio: to `none` on the un-faulted data. Errors against the true rig; σ: the "
          "filter's own.\n")
    print("| sequence | online-calib | ATE | / un-faulted | time shift [ms] (σ) | rotation err [°] "
          "(σ max) | translation err [mm] (σ max) |")
    print("|---|---|---|---|---|---|---|")
    for key, label in SEQS:
        truth = truths.get(key + "_fault")
        base = ate(load(runs, f"{key}_att_off"))
        for c in ("none", "time", "extrinsics", "time_extrinsics"):
            d = load(runs, f"{key}_fault_calib_{c}")
            if not d or not truth:
                continue
            s, _, r, t, st, sr, sp = calib_errors(d, truth)
            print(f"| {label} | {c} | {f4(ate(d))} | {ratio(ate(d), base)} | {s:.2f} ({st:.2f}) "
                  f"| {r:.3f} ({sr:.3f}) | {t:.2f} ({sp:.2f}) |")
    print()


def table_calib_cost(runs, truths):
    print("### Online calibration on the un-faulted data (cost; `--mode dsvio --online-calib X`)\n")
    print("| sequence | online-calib | ATE | / none | ms/frame | / none | time shift [ms] | "
          "rotation err [°] | translation err [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key, label in SEQS:
        truth = truths.get(key)
        base = load(runs, f"{key}_att_off")
        if not base:
            continue
        for c in ("none", "time", "extrinsics", "time_extrinsics"):
            d = base if c == "none" else load(runs, f"{key}_calib_{c}")
            if not d:
                continue
            cal = "| n/a | n/a | n/a |"
            if truth:
                s, _, r, t, *_ = calib_errors(d, truth)
                cal = f"| {s:.2f} | {r:.3f} | {t:.2f} |"
            print(f"| {label} | {c} | {f4(ate(d))} | {ratio(ate(d), ate(base))} | {ms(d):.2f} | "
                  f"{ratio(ms(d), ms(base))} {cal}")
    print()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", required=True)
    p.add_argument("--replays", required=True)
    p.add_argument("--clip", default="")
    a = p.parse_args()
    truths = {}
    for key in ("V2_01", "V1_03"):
        for suffix in ("", "_fault"):
            t = replay_truth(os.path.join(a.replays, key + suffix))
            if t:
                truths[key + suffix] = t
    t = clip_truth(os.path.join(os.path.dirname(a.runs), "data", "MH_01_clip_fault.truth.txt"))
    if t:
        truths["MH01clip_fault"] = t
        truths["MH01clip"] = (0.0, t[1])
    table_coupling(a.runs)
    folders = {"V2_01": os.path.join(a.replays, "V2_01"),
               "V1_03": os.path.join(a.replays, "V1_03"), "MH01clip": a.clip}
    table_policy(a.runs, folders)
    table_calib_fault(a.runs, truths)
    table_calib_cost(a.runs, truths)


if __name__ == "__main__":
    main()
