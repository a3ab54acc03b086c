#!/usr/bin/env python3
"""Makes a EuRoC folder whose IMU and ground-truth CSVs span MINUTES (200 Hz, the real clip's rows
repeated with shifted stamps and positions) around the real clip's images, to measure what the CSVs
cost in memory without rendering a long sequence.

usage: scripts/long_csv_dataset.py SOURCE_CLIP OUTPUT_DIR [MINUTES] [--list-frames]   (default 30)
  --list-frames: the cam0/cam1 lists span MINUTES too (20 Hz rows after the clip's, naming images
  that do not exist: `dsvio run` skips them, counted), to measure what the image index of a
  full-length sequence costs.
"""
import os, shutil, sys

args = [a for a in sys.argv[1:] if a != "--list-frames"]
list_frames = len(args) < len(sys.argv) - 1
src, out = args[0], args[1]
minutes = float(args[2]) if len(args) > 2 else 30.0
m_src, m_out = os.path.join(src, "mav0"), os.path.join(out, "mav0")
if os.path.exists(out):
    shutil.rmtree(out)
os.makedirs(m_out)
for cam in ("cam0", "cam1"):
    os.makedirs(os.path.join(m_out, cam))
    os.symlink(os.path.abspath(os.path.join(m_src, cam, "data")), os.path.join(m_out, cam, "data"))
    for f in ("data.csv", "sensor.yaml"):
        shutil.copy(os.path.join(m_src, cam, f), os.path.join(m_out, cam, f))
for f in os.listdir(m_src):
    if f.endswith(".yaml"):
        shutil.copy(os.path.join(m_src, f), os.path.join(m_out, f))


def extend(sub):
    os.makedirs(os.path.join(m_out, sub))
    for f in os.listdir(os.path.join(m_src, sub)):
        if f != "data.csv":
            shutil.copy(os.path.join(m_src, sub, f), os.path.join(m_out, sub, f))
    lines = open(os.path.join(m_src, sub, "data.csv")).read().splitlines()
    header = [l for l in lines if l.startswith("#")]
    rows = [l.split(",") for l in lines if l and not l.startswith("#")]
    t0, t1 = int(rows[0][0]), int(rows[-1][0])
    period = t1 - t0 + (t1 - t0) // (len(rows) - 1)
    end = t0 + int(minutes * 60e9)
    with open(os.path.join(m_out, sub, "data.csv"), "w") as w:
        w.write("\n".join(header) + "\n")
        k = 0
        while True:
            for r in rows:
                t = int(r[0]) + k * period
                if t > end:
                    return
                w.write(",".join([str(t)] + r[1:]) + "\n")
            k += 1


extend("imu0")
extend("state_groundtruth_estimate0")
if list_frames:
    for cam in ("cam0", "cam1"):
        csv = os.path.join(m_out, cam, "data.csv")
        rows = [l for l in open(csv).read().splitlines() if l and not l.startswith("#")]
        t0, t = int(rows[0].split(",")[0]), int(rows[-1].split(",")[0])
        with open(csv, "a") as w:
            while t + 50_000_000 <= t0 + int(minutes * 60e9):
                t += 50_000_000
                w.write(f"{t},{t}.png\n")
print(f"long_csv_dataset: {out}: {minutes} min of IMU and ground truth around the clip's images")
