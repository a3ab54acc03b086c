#!/usr/bin/env python3
"""Figures of a run through vision outages, against EuRoC ground truth.

usage: outage_metrics.py GT_CSV EST_TUM FIRST_FRAME_NS FRAMES START:DUR [START:DUR ...]
The estimate is aligned to the ground truth once (yaw + translation, both frames gravity-aligned;
closed form on all positions), then: poses / FRAMES, the largest |step - true step| between consecutive poses, and
for each outage [T, T+DUR) (seconds from the first frame) the drift after 1, 3 and 5 s of it,
|(p(T+d) - p(T)) - (p_gt(T+d) - p_gt(T))| (nan where the outage is shorter or has no pose), with
the yaw aligned on the 10 s before T alone (a global yaw error would rotate the displacement).
"""
import bisect
import math
import sys

sys.path.insert(0, __file__.rsplit('/', 1)[0])
from outage_drift import read_gt, read_tum  # noqa: E402


def sub(a, b):
    return [a[k] - b[k] for k in range(3)]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def interp(ts, ps, t):
    i = bisect.bisect_left(ts, t)
    if i == 0 or i >= len(ts):
        return None
    a = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
    return [(1 - a) * ps[i - 1][k] + a * ps[i][k] for k in range(3)]


def main():
    gt_t, gt_p = read_gt(sys.argv[1])
    est_t, est_p = read_tum(sys.argv[2])
    first = int(sys.argv[3])
    frames = int(sys.argv[4])
    pairs = [(t, interp(gt_t, gt_p, t), p) for t, p in zip(est_t, est_p)]
    pairs = [(t, g, p) for t, g, p in pairs if g is not None]
    n = len(pairs)
    mg = [sum(g[k] for _, g, _ in pairs) / n for k in range(3)]
    me = [sum(p[k] for _, _, p in pairs) / n for k in range(3)]
    sxy = sum((p[0] - me[0]) * (g[1] - mg[1]) - (p[1] - me[1]) * (g[0] - mg[0]) for _, g, p in pairs)
    sxx = sum((p[0] - me[0]) * (g[0] - mg[0]) + (p[1] - me[1]) * (g[1] - mg[1]) for _, g, p in pairs)
    th = math.atan2(sxy, sxx)

    def aligner(th, me, mg):
        c, s_ = math.cos(th), math.sin(th)

        def align(p):
            x, y, z = sub(p, me)
            return [c * x - s_ * y + mg[0], s_ * x + c * y + mg[1], z + mg[2]]
        return align

    align = aligner(th, me, mg)
    A = [align(p) for _, _, p in pairs]
    G = [g for _, g, _ in pairs]
    ate = math.sqrt(sum(norm(sub(a, g)) ** 2 for a, g in zip(A, G)) / n)
    steps = [norm(sub(sub(A[i + 1], A[i]), sub(G[i + 1], G[i]))) for i in range(n - 1)]
    k = max(range(n - 1), key=lambda i: steps[i])
    print('poses %d / %d frames = %.1f %%' % (len(est_t), frames, 100.0 * len(est_t) / frames))
    print('ATE (posyaw) %.4f m' % ate)
    print('largest step deviation %.4f m at %.2f s' % (steps[k], (pairs[k + 1][0] - first) * 1e-9))
    ts = [t for t, _, _ in pairs]
    for spec in sys.argv[5:]:
        s, d = (float(x) for x in spec.split(':'))
        t0 = first + int(s * 1e9)
        win = [(g, p) for t, g, p in pairs if t0 - 10e9 <= t <= t0]
        if len(win) > 10:
            wg = [sum(g[k] for g, _ in win) / len(win) for k in range(3)]
            we = [sum(p[k] for _, p in win) / len(win) for k in range(3)]
            a = sum((p[0] - we[0]) * (g[1] - wg[1]) - (p[1] - we[1]) * (g[0] - wg[0]) for g, p in win)
            b = sum((p[0] - we[0]) * (g[0] - wg[0]) + (p[1] - we[1]) * (g[1] - wg[1]) for g, p in win)
            local = aligner(math.atan2(a, b), we, wg)
            A = [local(p) for _, _, p in pairs]
        out = []
        for h in (1, 3, 5):
            i0 = bisect.bisect_left(ts, t0)
            i1 = bisect.bisect_left(ts, t0 + int(h * 1e9))
            if h > d + 1e-9 or i1 >= n or abs(ts[i0] - t0) > 6e7 or abs(ts[i1] - t0 - h * 1e9) > 6e7:
                out.append('nan')
                continue
            out.append('%.3f' % norm(sub(sub(A[i1], A[i0]), sub(G[i1], G[i0]))))
        print('outage @%gs for %gs: drift after 1/3/5 s: %s m' % (s, d, ' / '.join(out)))


if __name__ == '__main__':
    main()
