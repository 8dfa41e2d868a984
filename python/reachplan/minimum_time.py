"""The minimum-time model (paper Section IV).

``minimum_time`` plans the rest-to-rest time-optimal movement of the n-th order integrator
``x^(n) = u`` with ``|u| <= max_control`` (criterion (31): the duration itself). The control is
bang-bang, ``u = +-U`` alternating on the ``n`` intervals between the switching times

    t_i = start_time + T sin^2(pi i / (2n)),  i = 0..n                     (eq. 43)

(``n - 1`` interior switchings), and the duration is

    T = (2^(2(n-1)) (n-1)! L / U)^(1/n)                                     (eq. 42).

The trajectory is the exact piecewise polynomial of eq. 33 (position and every derivative;
``x^(n)`` is the piecewise-constant control and every higher derivative is 0). It is evaluated
from switching states computed in double-double arithmetic and the exact mirror symmetry
``x(T - t) = L - x(t)``, so the end state is the rest state exactly. Numerical contract
(measured against 50-digit mpmath): every derivative to 1e-15 of its largest magnitude over
the movement for n = 1..30 (:data:`MAX_ORDER`); larger orders raise
:class:`~reachplan.exceptions.IllConditionedError`.
"""

from __future__ import annotations

import numpy as np

from . import _core

__all__ = ["minimum_time", "MinimumTimeTrajectory", "switch_fractions", "MAX_ORDER"]

MAX_ORDER: int = _core.MINIMUM_TIME_MAX_ORDER
"""Largest order of the minimum-time model within the accuracy contract."""

def switch_fractions(order) -> np.ndarray:
    """The normalised switching times ``tau_i = sin^2(pi i / (2 order))``, i = 0..order
    (eq. 38), each correctly rounded (computed in double-double); read-only, shape (order+1,).
    """
    values = np.array(_core.minimum_time_switch_fractions(order))
    values.setflags(write=False)
    return values


MinimumTimeTrajectory = _core.MinimumTimeTrajectory



# The planner is the binding's function itself (signature and docstring declared with it in
# crates/reachplan-python/src/minimum_time.rs).
minimum_time = _core.minimum_time
