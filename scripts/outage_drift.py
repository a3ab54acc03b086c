#!/usr/bin/env python3
"""Drift of a TUM estimate through vision outages, against EuRoC ground truth (scripts/outage_bench.sh).

usage: outage_drift.py GT_CSV FIRST_FRAME_NS OUTAGE_S EST_TUM START_S [START_S ...]
For each outage [T, T+D) (seconds from the first frame): the position drift during it,
|(p(T+D) - p(T)) - (p_gt(T+D) - p_gt(T))|, and over the D seconds after it. Runs start from the
ground truth, so estimate and ground truth share the world frame (no alignment). Prints one line
per outage: T during_m after_m (nan when the estimate has no pose there).
"""
import bisect
import math
import sys


def read_gt(path):
    t, p = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            c = line.split(',')
            t.append(int(c[0]))
            p.append((float(c[1]), float(c[2]), float(c[3])))
    return t, p


def read_tum(path):
    t, p = [], []
    with open(path) as f:
        for line in f:
            c = line.split()
            if len(c) < 8 or line.startswith('#'):
                continue
            # seconds with nine decimals -> ns without going through a double of epoch seconds
            s, _, frac = c[0].partition('.')
            t.append(int(s) * 10**9 + int((frac + '000000000')[:9]))
            p.append((float(c[1]), float(c[2]), float(c[3])))
    return t, p


def at(ts, ps, t_ns, tol_ns):
    i = bisect.bisect_left(ts, t_ns)
    best = None
    for j in (i - 1, i):
        if 0 <= j < len(ts) and abs(ts[j] - t_ns) <= tol_ns:
            if best is None or abs(ts[j] - t_ns) < abs(ts[best] - t_ns):
                best = j
    return None if best is None else ps[best]


def drift(gt, est, t0, t1):
    a, b = at(*est, t0, 60_000_000), at(*est, t1, 60_000_000)
    ga, gb = at(*gt, t0, 10_000_000), at(*gt, t1, 10_000_000)
    if None in (a, b, ga, gb):
        return float('nan')
    return math.sqrt(sum(((b[k] - a[k]) - (gb[k] - ga[k])) ** 2 for k in range(3)))


def main():
    gt = read_gt(sys.argv[1])
    first = int(sys.argv[2])
    dur = float(sys.argv[3])
    est = read_tum(sys.argv[4])
    for s in sys.argv[5:]:
        t = first + int(float(s) * 1e9)
        d = int(dur * 1e9)
        print(s, '%.4f' % drift(gt, est, t, t + d), '%.4f' % drift(gt, est, t + d, t + 2 * d))


if __name__ == '__main__':
    main()
