#!/usr/bin/env python3
"""Online-calibration errors of `dsvio run` against two references on a real-IMU replay.

  calib_truth_frames.py --replay DIR RUN.json [RUN.json ...]

A replay (`dsvio sim --replay`) renders its cameras on the ground truth's body frame B with the
rig of simulation.txt (true_T_C0toI, timeshift_cam_imu_true_ms), but its IMU rows are the real
IMU's, whose axes are not exactly B's (the ground truth's own body calibration): fitted from the
gyro against the ground truth's rates (gyro_truth_alignment.py: ω_I = (I + [φ]×) ω_B, clock τ).
The extrinsics the IMU sees are therefore T_cam_imu = T_cam_B · T_B_I with R_ItoB = exp(-[φ]×)
(the translation of B vs the IMU cannot be told from the gyro: it is taken as zero). Per run:
time-shift error, rotation error (deg; vector in cam0, the filter's left-multiplied error) and
translation error of T_cam_imu (mm, per axis) against both references, each axis also in units of
the filter's own σ.
"""
import argparse
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gyro_truth_alignment as gta  # noqa: E402


def mat(rows):
    return [list(r) for r in rows]


def mm(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(len(B))) for j in range(len(B[0]))]
            for i in range(len(A))]


def tr(A):
    return [[A[j][i] for j in range(len(A))] for i in range(len(A[0]))]


def expso3(w):
    th = math.sqrt(sum(v * v for v in w))
    K = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    if th < 1e-12:
        return [[(1.0 if i == j else 0.0) + K[i][j] for j in range(3)] for i in range(3)]
    a, b = math.sin(th) / th, (1 - math.cos(th)) / th ** 2
    K2 = mm(K, K)
    return [[(1.0 if i == j else 0.0) + a * K[i][j] + b * K2[i][j] for j in range(3)]
            for i in range(3)]


def logso3(R):
    c = max(-1.0, min(1.0, (R[0][0] + R[1][1] + R[2][2] - 1) / 2))
    th = math.acos(c)
    v = [R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]]
    s = 0.5 if th < 1e-9 else th / (2 * math.sin(th))
    return [s * x for x in v]


def inverse(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def rows4(v):
    return [list(v[0:4]), list(v[4:8]), list(v[8:12]), [0.0, 0.0, 0.0, 1.0]]


def errors(T_true, T_est):
    """Rotation error vector δθ (deg, cam0) with R_true = (I - [δθ]×) R_est, translation (mm)."""
    R_true = [r[:3] for r in T_true[:3]]
    R_est = [r[:3] for r in T_est[:3]]
    # (I - [δθ]×) ≈ R_true R_estᵀ  ->  δθ = -log(R_true R_estᵀ)
    d = [-math.degrees(x) for x in logso3(mm(R_true, tr(R_est)))]
    p = [1e3 * (T_true[i][3] - T_est[i][3]) for i in range(3)]
    return d, p


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--replay", required=True)
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    text = open(os.path.join(a.replay, "simulation.txt")).read()
    shift_true = float(re.search(r"timeshift_cam_imu_true_ms:\s*(\S+)", text).group(1)) * 1e-3
    v = [float(x) for x in re.search(r"true_T_C0toI:([^\n]*)", text).group(1).split()]
    T_cam_imu_render = inverse(rows4(v))
    phi, tau, _, used = gta.fit(a.replay)
    R_ItoB = expso3([-x for x in phi])
    T_BI = [R_ItoB[0] + [0.0], R_ItoB[1] + [0.0], R_ItoB[2] + [0.0], [0.0, 0.0, 0.0, 1.0]]
    T_cam_imu_imu = mm(T_cam_imu_render, T_BI)
    print(f"{a.replay}: IMU axes vs ground-truth body phi = "
          f"[{', '.join(f'{math.degrees(x):.3f}' for x in phi)}] deg (|phi| "
          f"{math.degrees(norm(phi)):.3f}), clock tau {tau * 1e3:.3f} ms ({used} samples)")
    print(f"  the two references differ by "
          f"{norm(errors(T_cam_imu_render, T_cam_imu_imu)[0]):.3f} deg")
    for run in a.runs:
        c = json.load(open(run))["calibration"]
        T_est = rows4(c["cam0"]["T_cam_imu"])
        sr = c["cam0"].get("rotation_std_deg", [0, 0, 0])
        sp = [1e3 * x for x in c["cam0"].get("translation_std_m", [0, 0, 0])]
        st = c.get("timeshift_cam_imu_std_s", 0.0) * 1e3
        dt = (c["timeshift_cam_imu_s"] - shift_true) * 1e3
        print(f"{os.path.basename(run)}: time shift err {dt:+.3f} ms (sigma {st:.3f})")
        for name, T in (("renderer truth", T_cam_imu_render), ("IMU-frame truth", T_cam_imu_imu)):
            d, p = errors(T, T_est)

            def z(e, s):
                return "/".join(f"{x / y:+.1f}" if y > 0 else "n/a" for x, y in zip(e, s))

            print(f"  vs {name:15s}: rotation {norm(d):.3f} deg [{', '.join(f'{x:+.3f}' for x in d)}]"
                  f" ({z(d, sr)} sigma); translation {norm(p):.2f} mm "
                  f"[{', '.join(f'{x:+.2f}' for x in p)}] ({z(p, sp)} sigma)")


if __name__ == "__main__":
    main()
