"""Minimum-effort evaluation and planning against NumPy and Ruckig.

Run from the repository root (after ``pip install .[bench]`` or ``maturin develop --release``):

    python benchmarks/bench_minimum_effort.py

Measures, side by side in one run, with the cases interleaved round by round so that load
changes on a shared machine hit every case alike:

1. evaluating 10^7 samples of a minimum-jerk trajectory (``traj(t, out=out)`` into a
   preallocated array, and ``traj(t)`` allocating its result) against
   - ``np.copyto(out, src)``: the time NumPy needs just to write an output array of that size
     (target: within 1.5x); for the allocating ``traj(t)`` also against ``src.copy()``, NumPy
     allocating and writing an array of that size (fresh pages cost the same to both), and
   - NumPy's in-place Horner evaluation of the same quintic polynomial of t
     (``out = c5 t; out += c4; out *= t; ...``, 10 array passes; target: faster);
2. one sample ``traj(0.2)`` from Python against Ruckig's ``Trajectory.at_time(0.2)`` for a 1-DoF
   rest-to-rest trajectory of the same length and duration (target: no slower);
3. planning one rest-to-rest minimum-jerk movement, ``reachplan.minimum_jerk(0.0, 0.3, 0.5)``,
   against ``Ruckig.calculate`` for a 1-DoF rest-to-rest move of 0.3 in 0.5 s (max_velocity 1,
   max_acceleration 10, max_jerk 100; no intermediate waypoints) (target: no slower).

Every case reports the best and the median of its rounds (per-call cases: ``timeit`` with many
calls per round, time per call). Ratios are ours / peer (below 1 is faster), of the best
rounds, of the medians, and paired (median of the per-round ratios). The script prints two
tables and exits 0; it asserts nothing about time.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
import timeit

import numpy as np

import reachplan as rp

try:
    import ruckig
    from ruckig import InputParameter, Result, Ruckig
    from ruckig import Trajectory as RuckigTrajectory
except ImportError:  # pragma: no cover - the bench extra installs it
    ruckig = None

START, END, DURATION = 0.0, 0.3, 0.5


def horner_coefficients() -> list[float]:
    """Monomial coefficients in t (highest first) of START + L (10 s^3 - 15 s^4 + 6 s^5),
    s = t / DURATION: the minimum-jerk position as a plain quintic for NumPy."""
    length = END - START
    return [6 * length / DURATION**5, -15 * length / DURATION**4, 10 * length / DURATION**3,
            0.0, 0.0, START]


def numpy_horner(t: np.ndarray, out: np.ndarray, coefficients: list[float]) -> None:
    """In-place Horner: out = (((c5 t + c4) t + c3) t + c2) t + c1) t + c0."""
    np.multiply(t, coefficients[0], out=out)
    for c in coefficients[1:-1]:
        out += c
        out *= t
    out += coefficients[-1]


def bulk_round(cases: dict, results: dict) -> None:
    for name, function in cases.items():
        begin = time.perf_counter()
        function()
        results[name].append(time.perf_counter() - begin)


def per_call_round(cases: dict, results: dict, number: int) -> None:
    for name, function in cases.items():
        results[name].append(timeit.timeit(function, number=number) / number)


def ruckig_problem():
    parameters = InputParameter(1)
    parameters.current_position = [START]
    parameters.current_velocity = [0.0]
    parameters.current_acceleration = [0.0]
    parameters.target_position = [END]
    parameters.target_velocity = [0.0]
    parameters.target_acceleration = [0.0]
    parameters.max_velocity = [1.0]
    parameters.max_acceleration = [10.0]
    parameters.max_jerk = [100.0]
    generator = Ruckig(1)
    trajectory = RuckigTrajectory(1)
    result = generator.calculate(parameters, trajectory)
    if result not in (Result.Working, Result.Finished):
        raise SystemExit(f"ruckig failed: {result}")
    return parameters, generator, trajectory


def fmt_time(seconds: float) -> str:
    if seconds >= 1e-3:
        return f"{seconds * 1e3:8.2f} ms"
    if seconds >= 1e-6:
        return f"{seconds * 1e6:8.2f} us"
    return f"{seconds * 1e9:8.1f} ns"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=10**7, help="bulk samples (10^7)")
    parser.add_argument("--rounds", type=int, default=9, help="interleaved rounds (9)")
    parser.add_argument("--calls", type=int, default=20000,
                        help="calls per round of the per-call cases (20000)")
    args = parser.parse_args(argv)
    if ruckig is None:
        print("ruckig is not installed: pip install '.[bench]'", file=sys.stderr)
        return 1

    print(f"python {platform.python_version()}, numpy {np.__version__}, ruckig "
          f"{getattr(ruckig, '__version__', '?')}, reachplan {rp.__version__}")
    print(f"cpus {os.cpu_count()}, RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS')}, "
          f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE')} (BLAS is not used here)")
    print(f"{args.samples} samples, {args.rounds} interleaved rounds, {args.calls} calls per "
          "per-call round\n")

    reach = rp.minimum_jerk(START, END, DURATION)
    t = np.linspace(0.0, DURATION, args.samples)
    out = np.empty_like(t)
    source = np.full_like(t, 0.5)
    scratch = np.empty_like(t)
    coefficients = horner_coefficients()

    # The two evaluations agree (same polynomial), so the comparison is like for like.
    reach(t, out=out)
    numpy_horner(t, scratch, coefficients)
    agreement = float(np.max(np.abs(out - scratch)))

    bulk = {
        "reachplan traj(t, out=out)": lambda: reach(t, out=out),
        "reachplan traj(t)": lambda: reach(t),
        "numpy copyto(out, src)": lambda: np.copyto(out, source),
        "numpy src.copy() (allocates)": lambda: source.copy(),
        "numpy in-place Horner": lambda: numpy_horner(t, scratch, coefficients),
    }
    bulk_times = {name: [] for name in bulk}
    for _ in range(2):   # warm-up: page in every array, start the thread pool
        bulk_round(bulk, {name: [] for name in bulk})
    for _ in range(args.rounds):
        bulk_round(bulk, bulk_times)

    parameters, generator, ruckig_trajectory = ruckig_problem()
    # Local names on both sides, so that neither pays for module-global lookups.
    start, end, duration, plan = START, END, DURATION, rp.minimum_jerk
    calculate, at_time = generator.calculate, ruckig_trajectory.at_time
    per_call = {
        "reachplan traj(0.2)": lambda: reach(0.2),
        "ruckig Trajectory.at_time(0.2)": lambda: at_time(0.2),
        "reachplan minimum_jerk(0.0, 0.3, 0.5)": lambda: plan(start, end, duration),
        "ruckig Ruckig.calculate (1 DoF)": lambda: calculate(parameters, ruckig_trajectory),
    }
    call_times = {name: [] for name in per_call}
    per_call_round(per_call, {name: [] for name in per_call}, args.calls // 10)
    for _ in range(args.rounds):
        per_call_round(per_call, call_times, args.calls)

    print(f"{'case':<40}{'best':>12}{'median':>12}")
    for name, values in list(bulk_times.items()) + list(call_times.items()):
        print(f"{name:<40}{fmt_time(min(values)):>12}{fmt_time(statistics.median(values)):>12}")

    def ratio(a: str, b: str, table: dict, use=statistics.median) -> float:
        return use(table[a]) / use(table[b])

    rows = [
        ("traj(t, out=out) / np.copyto", "reachplan traj(t, out=out)", "numpy copyto(out, src)",
         bulk_times, 1.5, "<= 1.5"),
        ("traj(t) / np.copyto", "reachplan traj(t)", "numpy copyto(out, src)", bulk_times,
         1.5, "<= 1.5"),
        ("traj(t) / src.copy() (both allocate)", "reachplan traj(t)",
         "numpy src.copy() (allocates)", bulk_times, 1.5, "<= 1.5"),
        ("traj(t, out=out) / NumPy Horner", "reachplan traj(t, out=out)",
         "numpy in-place Horner", bulk_times, 1.0, "< 1"),
        ("traj(t) / NumPy Horner", "reachplan traj(t)", "numpy in-place Horner", bulk_times,
         1.0, "< 1"),
        ("traj(0.2) / ruckig at_time(0.2)", "reachplan traj(0.2)",
         "ruckig Trajectory.at_time(0.2)", call_times, 1.0, "<= 1"),
        ("minimum_jerk / ruckig calculate", "reachplan minimum_jerk(0.0, 0.3, 0.5)",
         "ruckig Ruckig.calculate (1 DoF)", call_times, 1.0, "<= 1"),
    ]
    def paired(a: str, b: str, table: dict) -> float:
        """Median over rounds of the ratio within each round (both measured back to back)."""
        return statistics.median(x / y for x, y in zip(table[a], table[b]))

    print(f"\n{'ratio (ours / peer)':<38}{'of best':>9}{'of median':>11}{'paired':>8}"
          f"{'target':>8}{'met (best)':>12}")
    for label, ours, peer, table, limit, target in rows:
        best = ratio(ours, peer, table, min)
        median = ratio(ours, peer, table)
        pair = paired(ours, peer, table)
        met = best <= limit if "=" in target else best < limit
        print(f"{label:<38}{best:>9.3f}{median:>11.3f}{pair:>8.3f}{target:>8}"
              f"{'yes' if met else 'NO':>12}")
    print("best: ratio of the fastest rounds (the usual estimate on a quiet machine); median: "
          "of the medians;\npaired: median over rounds of the ratio measured back to back in "
          "each round (robust to load drifts).")
    print(f"\nmax |reachplan - NumPy Horner| over the {args.samples} samples: {agreement:.2e}")
    print(f"load average at the end: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
