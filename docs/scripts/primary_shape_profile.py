"""How well the data determine a Beta decomposition's primary submovement (docs/analysis.md).

    python docs/scripts/primary_shape_profile.py [FOLDER] [--every 8] [--change 0.2]

FOLDER (default $REACHPLAN_SHARED_DATA, else the fixtures in ``tests/data``) holds
``tathum_aiming/`` with the trial files ``par1_trial_<k>.csv`` anywhere below it. For every
``every``-th trial: ``rp.decompose(kernel="beta")`` with the default options, then a profile of
the fit in the primary submovement's ``a``, ``b`` and ``duration``: each is held at (1 -
change) and (1 + change) times its fitted value while every other parameter is fitted again
(scipy ``least_squares`` from the decomposition's solution, the decomposition's bounds).
Printed per trial and parameter: the likelihood-ratio statistic n ln(RSS_held / RSS), with n
the fitted coordinates, and with n replaced by the effective number of independent residuals
n (1 - rho) / (1 + rho) (rho: lag-1 autocorrelation of the residuals, mean over axes). Under
the fit's own Gaussian model a value whose statistic stays below 3.84 (chi-squared, one degree
of freedom, 95 %) is not distinguished from the fitted one by the data; a negative statistic
means the held fit found a lower RSS than the decomposition (another local minimum).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

import reachplan as rp
from reachplan.analysis.superposition import Superposition

sys.path.insert(0, str(Path(__file__).resolve().parent))
from decompose_shared_data import FIXTURES, trial_files  # noqa: E402

decompose_module = sys.modules["reachplan.analysis.decompose"]
CHI2_95 = 3.84


def profile(recording, change):
    """(rows of (parameter, factor, statistic, effective statistic), n, n_eff, K)."""
    result = rp.decompose(recording, kernel="beta")
    usable = np.isfinite(result.positions).all(axis=1)
    time, observed = result.time[usable], result.positions[usable]
    layout = Superposition("beta", observed.shape[1], result.count)
    rate = 1.0 / float(np.median(np.diff(result.time)))
    lower, upper, _ = decompose_module._bounds(layout, result.window, rate, observed)
    problem = decompose_module._Problem(layout, time, observed)
    params = np.array(result.params)
    residual = problem.residual(params)
    rss = float(residual @ residual)
    per_axis = residual.reshape(-1, observed.shape[1])
    rho = float(np.mean([np.corrcoef(per_axis[:-1, j], per_axis[1:, j])[0, 1]
                         for j in range(observed.shape[1])]))
    n = observed.size
    n_effective = n * (1.0 - rho) / (1.0 + rho)
    primary = int(np.flatnonzero(result.submovements.role.to_numpy() == "primary")[0])
    rows = []
    for name in ("a", "b", "duration"):
        index = layout.index(primary, name)
        for factor in (1.0 - change, 1.0 + change):
            held = params[index] * factor
            if not lower[index] < held < upper[index]:
                rows.append((name, factor, np.nan, np.nan))
                continue
            low, high = lower.copy(), upper.copy()
            low[index], high[index] = held * (1 - 1e-9), held * (1 + 1e-9)
            inset = 1e-9 * np.where(np.isfinite(high - low), high - low, 0.0)
            start = np.clip(np.where(np.arange(params.size) == index, held, params),
                            low + inset, high - inset)
            fit = least_squares(problem.residual, start, jac=problem.jacobian, bounds=(low, high),
                                x_scale="jac", ftol=1e-8, xtol=1e-8, max_nfev=400)
            ratio = np.log(2.0 * fit.cost / rss)
            rows.append((name, factor, n * ratio, n_effective * ratio))
    return rows, n, n_effective, result.count


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", default=os.environ.get("REACHPLAN_SHARED_DATA"))
    parser.add_argument("--every", type=int, default=8, help="every k-th trial (default 8)")
    parser.add_argument("--change", type=float, default=0.2,
                        help="relative change of the held parameter (default 0.2)")
    args = parser.parse_args(argv)
    folder = Path(args.folder) if args.folder else FIXTURES
    statistics, effective = [], []
    for path in trial_files(folder)[::args.every]:
        if path.stat().st_size == 0:
            continue
        recording = rp.read_recordings(path, preset="tathum")[0]
        rows, n, n_effective, count = profile(recording, args.change)
        text = "; ".join(f"{name} x{factor:.2f}: {value:+.1f} ({value_eff:+.1f})"
                         for name, factor, value, value_eff in rows)
        print(f"{path.stem}: K = {count}, n = {n}, n_eff = {n_effective:.0f} | {text}")
        statistics += [r[2] for r in rows if r[0] != "duration" and np.isfinite(r[2])]
        effective += [r[3] for r in rows if r[0] != "duration" and np.isfinite(r[3])]
    statistics, effective = np.array(statistics), np.array(effective)
    print(f"shape refits (a, b held at x{1 - args.change:.2f} and x{1 + args.change:.2f}): "
          f"{statistics.size}")
    print(f"  statistic below {CHI2_95} (n = fitted coordinates): "
          f"{np.mean(statistics < CHI2_95):.0%}; below 0 (a lower RSS found): "
          f"{np.mean(statistics < 0):.0%}")
    print(f"  statistic below {CHI2_95} (n = effective residuals): {np.mean(effective < CHI2_95):.0%}")


if __name__ == "__main__":
    main()
