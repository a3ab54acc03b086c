#!/usr/bin/env python3
"""Copy a EuRoC ASL folder with a known calibration error, for checking online calibration.

  perturb_calibration.py SRC DST --timeshift-ms 8 --rotation-deg 0.5 --translation-mm 5

- Time: the IMU and ground-truth stamps are moved by +timeshift (the images keep theirs), so the
  true Kalibr timeshift_cam_imu (t_imu = t_cam + shift) is +timeshift while the written
  calibration still says 0.
- Extrinsics: cam0's and cam1's T_BS in sensor.yaml are both left-multiplied by one rigid
  transform (rotation about (1, 1, 1), translation along (1, -1, 0.5)), so the stereo extrinsic
  stays exact and the written cam0 extrinsic is off by that transform. The truth is the source's.
Images are symlinked, CSV/YAML copied. Prints the truth in Kalibr's form.
"""
import argparse
import math
import os
import re
import shutil
import sys



def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(len(B))) for j in range(len(B[0]))]
            for i in range(len(A))]


def rigid_inverse(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def rot(axis, deg):
    n = math.sqrt(sum(v * v for v in axis))
    x, y, z = (v / n for v in axis)
    t = math.radians(deg)
    K = [[0, -z, y], [z, 0, -x], [-y, x, 0]]
    KK = matmul(K, K)
    return [[(i == j) + math.sin(t) * K[i][j] + (1 - math.cos(t)) * KK[i][j] for j in range(3)]
            for i in range(3)]


def read_tbs(text):
    m = re.search(r"T_BS:\s*\n(?:.*\n)*?\s*data:\s*\[([^\]]*)\]", text)
    v = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
    return m, [v[0:4], v[4:8], v[8:12], v[12:16]]


def shift_csv(src, dst, shift_ns):
    with open(src) as f, open(dst, "w") as g:
        for line in f:
            if line.startswith("#") or not line.strip():
                g.write(line)
                continue
            stamp, rest = line.split(",", 1)
            g.write(f"{int(stamp) + shift_ns},{rest}")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("src")
    p.add_argument("dst")
    p.add_argument("--timeshift-ms", type=float, default=0.0)
    p.add_argument("--rotation-deg", type=float, default=0.0)
    p.add_argument("--translation-mm", type=float, default=0.0)
    a = p.parse_args()
    src, dst = os.path.join(a.src, "mav0"), os.path.join(a.dst, "mav0")
    if os.path.exists(a.dst):
        sys.exit(f"{a.dst}: exists")
    shift_ns = int(round(a.timeshift_ms * 1e6))
    R = rot([1, 1, 1], a.rotation_deg)
    tn = math.sqrt(1 + 1 + 0.25)
    t = [v / tn * a.translation_mm * 1e-3 for v in (1.0, -1.0, 0.5)]
    D = [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]
    for entry in sorted(os.listdir(src)):
        s, d = os.path.join(src, entry), os.path.join(dst, entry)
        if not os.path.isdir(s):
            os.makedirs(dst, exist_ok=True)
            shutil.copy(s, d)
            continue
        os.makedirs(d)
        for f in os.listdir(s):
            fs, fd = os.path.join(s, f), os.path.join(d, f)
            if f == "data" and os.path.isdir(fs):
                os.symlink(os.path.abspath(fs), fd)
            elif f == "data.csv" and entry in ("imu0", "state_groundtruth_estimate0", "vicon0",
                                                "leica0"):
                shift_csv(fs, fd, shift_ns)
            elif f == "sensor.yaml" and entry in ("cam0", "cam1"):
                text = open(fs).read()
                m, T = read_tbs(text)
                Tw = matmul(D, T)
                data = ", ".join(repr(float(v)) for row in Tw for v in row)
                text = text[: m.start(1)] + data + text[m.end(1):]
                open(fd, "w").write(text)
                if entry == "cam0":
                    true_T_cam_imu = rigid_inverse(T)  # body = IMU for EuRoC
            else:
                shutil.copy(fs, fd)
    print(f"truth: timeshift_cam_imu_s {shift_ns * 1e-9:.6f}")
    print("truth: cam0 T_cam_imu " + " ".join(f"{v:.9f}" for row in true_T_cam_imu for v in row))


if __name__ == "__main__":
    main()
