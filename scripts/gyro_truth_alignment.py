#!/usr/bin/env python3
"""How well a EuRoC folder's ground-truth body frame matches its IMU's axes and clock.

  gyro_truth_alignment.py DIR [--max-rate DEG_S]

Least squares over the whole sequence: ω_imu(t) = (I + [φ]×) ω_gt(t + τ) + b, with ω_gt the
body rate from the ground-truth quaternions (central differences), so φ is the rotation of the
IMU's axes against the ground truth's body frame (small angle), τ the clock offset of the IMU
against the ground truth, b a constant gyro bias. A replay (`dsvio sim --replay`) renders its
cameras on the ground-truth body frame, so φ and τ are part of the camera-IMU calibration its real
IMU sees, beyond what simulation.txt records as the truth.
"""
import argparse
import bisect
import math
import os


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def qlog(q):
    w, x, y, z = q
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    n = math.sqrt(x * x + y * y + z * z)
    if n < 1e-15:
        return (0.0, 0.0, 0.0)
    a = 2.0 * math.atan2(n, w) / n
    return (a * x, a * y, a * z)


def rows(path):
    with open(path) as f:
        return [[float(v) for v in ln.split(",")] for ln in f if ln[0] != "#" and ln.strip()]


def solve(A, y):
    n = len(A)
    M = [A[i][:] + [y[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(n):
            if r != c:
                f = M[r][c] / M[c][c]
                M[r] = [a - f * b for a, b in zip(M[r], M[c])]
    return [M[i][n] / M[i][i] for i in range(n)]


def fit(folder):
    """(phi [rad] x3, tau [s], gyro bias x3, samples used) for a EuRoC folder."""
    gt = rows(os.path.join(folder, "mav0", "state_groundtruth_estimate0", "data.csv"))
    imu = rows(os.path.join(folder, "mav0", "imu0", "data.csv"))
    imu_t = [int(r[0]) for r in imu]
    rates = []
    for k in range(1, len(gt) - 1):
        q0 = (gt[k - 1][4], -gt[k - 1][5], -gt[k - 1][6], -gt[k - 1][7])  # inverse
        q2 = tuple(gt[k + 1][4:8])
        dt = (gt[k + 1][0] - gt[k - 1][0]) * 1e-9
        w = [v / dt for v in qlog(qmul(q0, q2))]
        rates.append((int(gt[k][0]), w))
    # ω̇ for the clock term, from neighbouring rates.
    N = [[0.0] * 7 for _ in range(7)]
    y = [0.0] * 7
    used = 0
    for k in range(1, len(rates) - 1):
        t, w = rates[k]
        # The nearest IMU sample within 0.1 ms: real EuRoC truth is stamped a few µs off the IMU.
        j = bisect.bisect_left(imu_t, t)
        j = min((i for i in (j - 1, j) if 0 <= i < len(imu_t)), key=lambda i: abs(imu_t[i] - t))
        if abs(imu_t[j] - t) > 100000:
            continue
        dt = (rates[k + 1][0] - rates[k - 1][0]) * 1e-9
        wd = [(rates[k + 1][1][i] - rates[k - 1][1][i]) / dt for i in range(3)]
        m = imu[j][1:4]
        # m - w = -[w]x φ + τ ẇ + b  ->  rows of the design matrix per axis
        Wx = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
        for i in range(3):
            row = [-Wx[i][0], -Wx[i][1], -Wx[i][2], wd[i]] + [1.0 if j == i else 0.0 for j in range(3)]
            r = m[i] - w[i]
            for u in range(7):
                y[u] += row[u] * r
                for v in range(7):
                    N[u][v] += row[u] * row[v]
        used += 1
    x = solve(N, y)
    return x[0:3], x[3], x[4:7], used


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    a = p.parse_args()
    phi, tau, bias, used = fit(a.dir)
    x = list(phi) + [tau] + list(bias)
    print(f"{a.dir}: {used} samples; IMU axes vs ground-truth body frame: phi = "
          f"[{', '.join(f'{math.degrees(v):.3f}' for v in phi)}] deg (|phi| "
          f"{math.degrees(math.sqrt(sum(v * v for v in phi))):.3f} deg); IMU clock vs ground "
          f"truth tau = {x[3] * 1e3:.2f} ms; gyro bias [{', '.join(f'{v:.4f}' for v in x[4:7])}] rad/s")


if __name__ == "__main__":
    main()
