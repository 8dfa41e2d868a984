"""Baseline for benchmarks/bench_fit.py: a straightforward scipy.optimize.least_squares fit of
the asymmetric Beta speed-profile model, written in NumPy, with the default numeric
(2-point) Jacobian.

    v(t) = (L / T) s^(a-1) (1-s)^(b-1) / B(a, b),  s = (t - t0) / T in (0, 1), 0 outside

Parameters x = (t0, T, L, a, b); bounds a, b >= 1 (the same box reachplan uses).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares
from scipy.special import betaln


def beta_speed(x, t):
    t0, duration, amplitude, a, b = x
    s = (t - t0) / duration
    inside = (s > 0.0) & (s < 1.0)
    v = np.zeros_like(t)
    si = s[inside]
    v[inside] = amplitude / duration * np.exp((a - 1.0) * np.log(si) + (b - 1.0) * np.log1p(-si)
                                              - betaln(a, b))
    return v


def fit_beta_speed(t, speed, x0, lower, upper):
    """Least-squares fit of the Beta speed profile to (t, speed); returns the solution x."""
    solution = least_squares(lambda x: beta_speed(x, t) - speed, x0, bounds=(lower, upper),
                             method="trf", x_scale="jac")
    return solution.x
