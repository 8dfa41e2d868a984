"""Fitting benchmark: the asymmetric Beta profile model fitted to 1000 segmented synthetic
movements, reachplan vs a straightforward NumPy + scipy least_squares fit
(benchmarks/baseline_beta_fit.py), plus the batch speed-up from 1 to 2 worker processes.

Movements: 3-D straight reaches, Beta(a, b) speed profiles with a in [1.5, 4], b in [2, 6],
duration 0.3-0.9 s, amplitude 0.1-0.4 m, 200 Hz, 0.2 mm white noise per coordinate, 0.4 s
rest on both sides. Each is preprocessed (10 Hz zero-phase Butterworth, central differences)
and segmented (5 % threshold) once, outside the timings; both fitters then get the same fit
window, starting values and bounds. Errors are relative errors of a, b and the duration
against the generating values.

    python benchmarks/bench_fit.py [--movements 1000] [--batch 600] [--repeat 3]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import reachplan as rp  # noqa: E402
from baseline_beta_fit import fit_beta_speed  # noqa: E402
from reachplan.fitting.synthetic import synthetic_recording  # noqa: E402


def movements(count, seed=2026):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        a, b = rng.uniform(1.5, 4.0), rng.uniform(2.0, 6.0)
        duration, amplitude = rng.uniform(0.3, 0.9), rng.uniform(0.1, 0.4)
        direction = rng.normal(size=3)
        start = rng.normal(0.0, 0.1, 3)
        end = start + amplitude * direction / np.linalg.norm(direction)
        start_time = rng.uniform(0.5, 1.0)
        trajectory = rp.beta_profile(start, end, duration, a=a, b=b, start_time=start_time)
        t, x = synthetic_recording(trajectory, rate=200.0, noise=0.0002, rng=rng)
        out.append(((t, x), dict(a=a, b=b, duration=duration, start_time=start_time,
                                 amplitude=amplitude)))
    return out


def relative_errors(estimates, truths):
    keys = ("a", "b", "duration")
    return {k: float(np.median([abs(e[k] - t[k]) / t[k] for e, t in zip(estimates, truths)]))
            for k in keys}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--movements", type=int, default=1000)
    parser.add_argument("--batch", type=int, default=600,
                        help="raw recordings in the 1-vs-2-worker batch timing (default 600)")
    parser.add_argument("--repeat", type=int, default=3,
                        help="timing repetitions, the fastest counts (default 3)")
    args = parser.parse_args(argv)

    data = movements(args.movements)
    truths = [truth for _, truth in data]
    prepared = []
    for (t, x), _ in data:
        kinematics, segments = rp.find_movements(t, x)
        segment = max((s for s in segments if s.accepted), key=lambda s: s.peak_speed)
        prepared.append((kinematics, segment))

    # Shared fit windows, starting values and bounds (taken from reachplan's automatic ones).
    setups = []
    for kinematics, segment in prepared:
        probe = rp.fit_segment(kinematics, segment, model="beta_profile", filter_model=False)
        names = ("start_time", "duration", "amplitude", "a", "b")
        x0 = np.array([probe.initial[k] for k in names])
        span = probe.time[-1] - probe.time[0]
        lower = np.array([probe.bounds["start_time"][0], 2.0 / kinematics.rate, 0.0, 1.0, 1.0])
        upper = np.array([probe.bounds["start_time"][1], span, np.inf, 50.0, 50.0])
        setups.append((probe.time.copy(), probe.speed.copy(), x0, lower, upper))

    def run_baseline():
        out = []
        for t, v, x0, lo, hi in setups:
            x = fit_beta_speed(t, v, x0, lo, hi)
            out.append(dict(start_time=x[0], duration=x[1], amplitude=x[2], a=x[3], b=x[4]))
        return out

    def run_reachplan(filter_model):
        return [rp.fit_segment(k, s, model="beta_profile", filter_model=filter_model).params
                for k, s in prepared]

    # The machine may be shared: every fitter runs --repeat times, interleaved, and the
    # fastest run of each counts (as timeit does).
    timings = {}
    results = {}
    runners = (("baseline (NumPy, numeric Jacobian)", run_baseline),
               ("reachplan, same objective (filter_model=False)", lambda: run_reachplan(False)),
               ("reachplan default (model filtered like the data)", lambda: run_reachplan(True)))
    for _ in range(args.repeat):
        for name, runner in runners:
            start = time.perf_counter()
            results[name] = runner()
            elapsed = time.perf_counter() - start
            timings[name] = min(timings.get(name, math.inf), elapsed)

    base = "baseline (NumPy, numeric Jacobian)"
    print(f"Beta speed-profile fits of {args.movements} segmented movements")
    print(f"{'fitter':<52} {'time (s)':>9} {'ms/fit':>7} {'speed-up':>9}  median rel. error a / b / T")
    for name, seconds in timings.items():
        errors = relative_errors(results[name], truths)
        print(f"{name:<52} {seconds:9.2f} {1e3 * seconds / args.movements:7.2f} "
              f"{timings[base] / seconds:8.1f}x  {errors['a']:.4f} / {errors['b']:.4f} / "
              f"{errors['duration']:.4f}")

    # Batch scaling: fit_batch over raw recordings (preprocessing + segmentation + fit).
    raw = [xy for xy, _ in data[:args.batch]]
    batch = {}
    for _ in range(2):
        for workers in (1, 2):
            start = time.perf_counter()
            out = rp.fit_batch(raw, model="beta_profile", workers=workers, progress=False)
            batch[workers] = min(batch.get(workers, math.inf), time.perf_counter() - start)
            assert all(r.ok for r in out)
    print(f"fit_batch of {len(raw)} raw recordings: 1 worker {batch[1]:.2f} s, 2 workers "
          f"{batch[2]:.2f} s, speed-up {batch[1] / batch[2]:.2f}x (os.cpu_count() = "
          f"{os.cpu_count()})")
    # Control: what 2 processes give for a trivially parallel pure-Python loop right now (the
    # ceiling for any batch speed-up on this machine at this load).
    from concurrent.futures import ProcessPoolExecutor

    n = 3_000_000
    start = time.perf_counter()
    _spin(n), _spin(n)
    serial = time.perf_counter() - start
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(_spin, [1, 1]))  # start the workers
        start = time.perf_counter()
        list(pool.map(_spin, [n, n]))
        parallel = time.perf_counter() - start
    print(f"control, two pure-Python loops: serial {serial:.2f} s, 2 processes {parallel:.2f} s, "
          f"speed-up {serial / parallel:.2f}x (the machine's free parallelism now)")


def _spin(count):
    total = 0
    for i in range(count):
        total += i * i
    return total


if __name__ == "__main__":
    main()
