"""The nonlinear least-squares fit of the speed model, on public scipy.optimize only.

Levenberg-Marquardt (:func:`scipy.optimize.leastsq`, MINPACK, analytic Jacobian, column
scaling from the Jacobian) runs first without bounds: it is fast, and the optimum is usually
inside the box. Its result is kept only if it converged strictly inside the box. Otherwise (its
optimum lies outside, it stepped out of the model's domain on the way, or it did not converge)
the trust-region reflective method (:func:`scipy.optimize.least_squares`, ``method="trf"``)
solves the bounded problem from the same start, so parameters stay in their domain by the
bounds. An integer shape parameter (the minimum-time ``order``) is chosen by fitting every
value in its bounds and keeping the smallest residual sum of squares.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Dict, List, Mapping, Sequence, Tuple

import numpy as np

from ..exceptions import DataError, InvalidArgumentError, ReachplanError
from .models import SpeedModel
from .window import FitWindow

__all__ = ["Solution", "SpeedFit", "solve", "fit_speed_model"]

#: MINPACK's tolerances (relative reduction of the sum of squares, relative step)
FTOL = XTOL = 1e-6


@dataclasses.dataclass(frozen=True)
class Solution:
    """What an optimizer found: the varied parameters ``x`` (k,), scipy's ``status`` (> 0:
    a convergence test was met) and ``message``, the ``active`` bounds (k,: -1 lower, 1
    upper, 0 none) and the ``method`` ("lm" or "trf")."""

    x: np.ndarray
    status: int
    message: str
    active: np.ndarray
    method: str


@functools.lru_cache(maxsize=None)
def _scipy_optimize():
    """(leastsq, least_squares), imported on first use (``import reachplan`` does not need
    scipy.optimize, which takes a while to import)."""
    from scipy.optimize import least_squares, leastsq

    return leastsq, least_squares


def solve(problem, x0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
          samples: int) -> Solution:
    """Minimise ``|problem.residual(x)|^2`` (``samples`` residuals) over ``lower < x < upper``
    from ``x0`` (strictly inside), as the module docstring describes."""
    leastsq, least_squares = _scipy_optimize()
    k = x0.size
    with np.errstate(all="ignore"):
        if k <= samples:
            try:
                x, _, _, message, status = leastsq(
                    problem.residual, x0, Dfun=problem.jacobian, full_output=True, ftol=FTOL,
                    xtol=XTOL, maxfev=100 * (k + 1))
            except InvalidArgumentError:
                pass  # a trial step left the model's domain: the bounded method decides
            else:
                if 1 <= status <= 4 and (x > lower).all() and (x < upper).all() \
                        and np.isfinite(problem.evaluate(x)[0]).all():
                    return Solution(x, int(status), str(message), np.zeros(k, dtype=int), "lm")
        result = least_squares(problem.residual, x0, jac=problem.jacobian,
                               bounds=(lower, upper), method="trf", x_scale="jac")
    return Solution(result.x, int(result.status), str(result.message), result.active_mask,
                    "trf")


@dataclasses.dataclass(frozen=True, eq=False)
class SpeedFit:
    """The solution of the speed fit: every parameter's value (``values``; ``duration`` also
    when the fit varied ``end_time``), the varied parameters ``free`` with the optimizer's
    ``solution``, the model speed (n,), residual (n,), its sum of squares and the Jacobian
    (n, k) at the solution."""

    values: Dict[str, float]
    free: Tuple[str, ...]
    solution: Solution
    model_speed: np.ndarray
    residual: np.ndarray
    rss: float
    jacobian: np.ndarray


def _discrete_choices(model: SpeedModel, fixed: Mapping, box: Mapping) -> List[Dict[str, int]]:
    choices: List[Dict[str, int]] = [{}]
    for name in model.discrete:
        if name in fixed:
            choices = [{name: int(fixed[name])}]
        else:
            lo, hi = box[name]
            choices = [{name: k} for k in range(int(math.ceil(lo)), int(math.floor(hi)) + 1)]
    return choices


def fit_speed_model(model: SpeedModel, window: FitWindow, operator, box: Mapping,
                    start_values: Mapping[str, float], free: Sequence[str],
                    use_end: bool, fixed: Mapping) -> SpeedFit:
    """Fit the speed model over ``window`` (model passed through ``operator``, None: raw) from
    ``start_values``, varying ``free`` within ``box``; every integer shape parameter is tried
    over its bounds. DataError when no fit gives a finite result."""
    free = tuple(free)
    lower = np.array([box[n][0] for n in free], dtype=float)
    upper = np.array([box[n][1] for n in free], dtype=float)
    best = None
    for choice in _discrete_choices(model, fixed, box):
        values = dict(start_values)
        values.update(choice)
        x0 = np.array([values[n] for n in free], dtype=float)
        try:
            problem = model.speed_problem(window, operator, values, free, use_end)
            if free:
                solution = solve(problem, x0, lower, upper, window.speed.size)
            else:
                solution = Solution(x0, 1, "all parameters fixed", np.zeros(0, dtype=int),
                                    "none")
            model_speed, jacobian = problem.evaluate(solution.x)
        except ReachplanError as error:
            raise DataError(f"model {model.name!r} cannot be fitted to this segment: {error}",
                            "positions") from None
        for name, v in zip(free, solution.x.tolist()):
            values[name] = v
        if use_end:
            values["duration"] = values["end_time"] - values["start_time"]
        residual = model_speed - window.speed
        rss = float(residual @ residual)
        if not math.isfinite(rss):
            continue
        if best is None or rss < best.rss:
            best = SpeedFit(values, free, solution, model_speed, residual, rss, jacobian)
    if best is None:
        raise DataError(f"model {model.name!r}: the fit produced no finite result for this "
                        "segment", "positions")
    return best
