"""Goodness of fit, information criteria and the diagnostics a fit reports.

AIC = n ln(RSS/n) + 2k and BIC = n ln(RSS/n) + k ln n over the n speed samples of the window,
with k the number of free speed-model parameters (timing, amplitude, shape; for
``minimum_time`` the chosen order counts as one). ``start``/``end`` and the noise variance are
the same for every model and are not counted.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Dict, List, Mapping, Sequence, Tuple

import numpy as np

from .models import SpeedModel
from .window import FitWindow

__all__ = ["Goodness", "goodness_of_fit", "parameters_at_bounds", "fit_notes",
           "segment_summary"]


@dataclasses.dataclass(frozen=True)
class Goodness:
    """``r_squared`` of the speed fit, ``aic``, ``bic``, RMSE of speed (m/s) and of the
    Euclidean position residual (m), ``n`` samples and ``k`` free parameters."""

    r_squared: float
    aic: float
    bic: float
    rmse_speed: float
    rmse_position: float
    n: int
    k: int


def _norm(vector) -> float:
    """Euclidean norm of a 1-D float array."""
    return math.sqrt(float(vector @ vector))


def goodness_of_fit(speed: np.ndarray, rss: float, position_residual: np.ndarray,
                    k: int) -> Goodness:
    """Goodness of fit of a speed fit with residual sum of squares ``rss`` over the observed
    ``speed`` (n,) and of the position fit with residual (n, dims), ``k`` free parameters."""
    n = speed.size
    deviation = speed - speed.sum() / speed.size
    tss = float((deviation * deviation).sum())
    log_term = n * math.log(max(rss, 1e-300) / n)
    squared = (position_residual * position_residual).sum(axis=1)
    return Goodness(r_squared=1.0 - rss / tss if tss > 0 else math.nan,
                    aic=log_term + 2 * k, bic=log_term + k * math.log(n),
                    rmse_speed=math.sqrt(rss / n),
                    rmse_position=math.sqrt(float(squared.sum() / squared.size)), n=n, k=k)


def parameters_at_bounds(values: Mapping[str, float], box: Mapping[str, Tuple[float, float]],
                         free: Sequence[str], active: np.ndarray) -> Tuple[str, ...]:
    """The free parameters that the optimizer left on a bound (its active set, or within a
    millionth of the bound's magnitude of it)."""
    out = []
    for name, flag in zip(free, np.asarray(active).tolist()):
        lo, hi = box[name]
        value = values[name]
        tol = 1e-6 * max(abs(lo) if math.isfinite(lo) else 0.0,
                         abs(hi) if math.isfinite(hi) else 0.0, 1e-3)
        if flag != 0 or value - lo <= tol or hi - value <= tol:
            out.append(name)
    return tuple(out)


def fit_notes(model: SpeedModel, values: Mapping[str, float], box: Mapping, fixed: Mapping,
              at_bounds: Sequence[str], converged: bool, message: str, r_squared: float,
              start: np.ndarray, end: np.ndarray) -> List[str]:
    """Diagnostics in plain words: parameters at a bound, a discrete parameter at the end of
    its range, no convergence, a poor fit, a path much longer than the straight line, fixed
    values outside the usual range."""
    notes = []
    for name in at_bounds:
        lo, hi = box[name]
        notes.append(f"{name} = {values[name]:.6g} is at its bound ({lo:.6g}, {hi:.6g}): the "
                     "optimum lies beyond it (widen the bound or question the model)")
    for name in model.discrete:
        if name not in fixed and values[name] in box[name]:
            notes.append(f"{name} = {values[name]} is at the end of the range tried {box[name]}")
    if not converged:
        notes.append(f"the optimizer did not converge: {message}")
    if math.isfinite(r_squared) and r_squared < 0.9:
        notes.append(f"poor fit: R^2 = {r_squared:.3f} < 0.9 (several submovements? wrong "
                     "segment? try another model or threshold)")
    distance = _norm(end - start)
    amplitude = values["amplitude"]
    if amplitude > 0 and abs(distance - amplitude) > 0.15 * amplitude:
        notes.append(f"the path length from the speed ({amplitude:.4g}) differs from "
                     f"the straight-line distance start-end ({distance:.4g}) by more than "
                     "15 %: a curved path or a poor segment")
    for name, (lo, hi) in box.items():
        if name in fixed and name not in model.discrete and not lo <= float(fixed[name]) <= hi:
            notes.append(f"fixed {name} = {fixed[name]!r} lies outside its usual range {(lo, hi)}")
    return notes


def segment_summary(window: FitWindow, segment) -> Dict[str, float]:
    """Kinematic summaries read from the data between the segment's onset and offset:
    ``duration`` (s), ``distance`` (m), ``peak_speed`` (m/s), ``peak_time_fraction`` and
    ``vmax_t_over_l``."""
    time, speed, positions = window.time, window.speed, window.positions
    first, last = window.first, window.last
    span = float(segment.offset - segment.onset)
    distance = _norm(positions[last] - positions[first]) if window.has_inside else math.nan
    peak = first + int(speed[first:last + 1].argmax()) if window.has_inside else \
        int(speed.argmax())
    return {
        "duration": span,
        "distance": distance,
        "peak_speed": float(speed[peak]),
        "peak_time_fraction": (float(time[peak]) - float(segment.onset)) / span
        if span > 0 else math.nan,
        "vmax_t_over_l": float(speed[peak]) * span / distance if distance > 0 else math.nan,
    }
