"""Benchmark: via points, reachplan vs scipy, in one run.

Run:  python benchmarks/bench_via_points.py

1. A via-point plan with given passage times (order 3, rest to rest; 1-D and 3-D; 1, 5 and 50
   via points): reachplan.minimum_effort(..., via=, via_times=) vs scipy's
   make_interp_spline(times, points, k=5, bc_type=(clamped, clamped)) (the same optimum).
   The maximum difference of the positions on 2001 times is printed relative to the distance.
2. Optimal passage times for 5 via points (order 3, 3-D): the time of one plan.
3. Evaluation per sample (10^6 samples, positions) of a 5-via-point trajectory against a
   single-segment minimum-jerk one (1-D and 3-D), and in 1-D against one segment whose ends
   move (nonzero boundary velocity and acceleration).
Timings are the best of several interleaved rounds; ratios are printed.
"""

from __future__ import annotations

import os

# scipy's banded solve of these systems runs on one thread either way; OpenBLAS's idle worker
# threads otherwise keep spinning after each scipy round and take the second core from the
# rounds that follow (the evaluation of 10^6 samples runs on both cores).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.interpolate import make_interp_spline  # noqa: E402

from timing import best_time  # noqa: E402

import reachplan as rp  # noqa: E402


def problem(dims, count, seed=0):
    rng = np.random.default_rng(seed)
    start, end = np.zeros(dims), np.ones(dims) * 0.3
    via = np.linspace(start, end, count + 2)[1:-1] + 0.05 * rng.normal(size=(count, dims))
    times = np.linspace(0.0, 0.8, count + 2)[1:-1]
    return start, end, via, times


def main():
    print("1. given passage times, order 3 (time per plan)")
    print(f"{'dims':>4} {'via':>4} {'reachplan':>12} {'scipy':>12} {'ratio':>7} {'max |diff| / L':>15}")
    for dims in (1, 3):
        for count in (1, 5, 50):
            start, end, via, times = problem(dims, count)
            clamped = [(1, np.zeros(dims)), (2, np.zeros(dims))]
            knots = np.concatenate([[0.0], times, [0.8]])
            points = np.vstack([start, via, end])
            if dims == 1:
                args = (0.0, 0.3, 0.8)
                kwargs = dict(order=3, via=list(via[:, 0]), via_times=list(times))
            else:
                args = (start, end, 0.8)
                kwargs = dict(order=3, via=via, via_times=times)

            def ours():
                return rp.minimum_effort(*args, **kwargs)

            def theirs():
                return make_interp_spline(knots, points, k=5, bc_type=(clamped, clamped))

            ours_time = theirs_time = np.inf
            for _ in range(3):
                ours_time = min(ours_time, best_time(ours, repeat=7, number=20))
                theirs_time = min(theirs_time, best_time(theirs, repeat=7, number=20))
            t = np.linspace(0.0, 0.8, 2001)
            difference = np.max(np.abs(np.asarray(ours()(t)).reshape(len(t), dims) - theirs()(t)))
            distance = np.linalg.norm(end - start)
            print(f"{dims:>4} {count:>4} {ours_time * 1e6:>10.1f}us {theirs_time * 1e6:>10.1f}us "
                  f"{theirs_time / ours_time:>6.1f}x {difference / distance:>15.1e}")

    print("\n2. optimal passage times, 5 via points, order 3")
    for dims in (1, 3):
        start, end, via, _ = problem(dims, 5)
        args = (0.0, 0.3, 0.8) if dims == 1 else (start, end, 0.8)
        points = list(via[:, 0]) if dims == 1 else via
        elapsed = best_time(lambda: rp.minimum_effort(*args, order=3, via=points), repeat=5, number=10)
        print(f"   {dims}-D: {elapsed * 1e3:.3f} ms per plan")

    print("\n3. evaluation, 10^6 samples, positions (time per sample)")
    t = np.linspace(-0.05, 0.85, 1_000_000)
    for dims in (1, 3):
        start, end, via, times = problem(dims, 5)
        if dims == 1:
            curved = rp.minimum_effort(0.0, 0.3, 0.8, via=list(via[:, 0]), via_times=list(times))
            straight = rp.minimum_jerk(0.0, 0.3, 0.8)
            moving = rp.minimum_effort(0.0, 0.3, 0.8, initial=[0.2, 0.1], final=[0.1, -0.3])
        else:
            curved = rp.minimum_effort(start, end, 0.8, via=via, via_times=times)
            straight = rp.minimum_jerk(start, end, 0.8)
            moving = None
        out = np.empty(t.shape + ((dims,) if dims > 1 else ()))
        ours = best_time(lambda: curved(t, out=out), repeat=7, number=3)
        single = best_time(lambda: straight(t, out=out), repeat=7, number=3)
        print(f"   {dims}-D: via points {ours * 1e9 / len(t):.2f} ns, single segment "
              f"{single * 1e9 / len(t):.2f} ns, ratio {ours / single:.2f}")
        if moving is not None:
            # One segment whose ends move (six nonzero Bernstein coefficients, as a via-point
            # segment has; the rest-to-rest segment has three).
            general = best_time(lambda: moving(t, out=out), repeat=7, number=3)
            print(f"   {dims}-D: one segment with moving ends {general * 1e9 / len(t):.2f} ns, "
                  f"via points / it {ours / general:.2f}")


if __name__ == "__main__":
    main()
