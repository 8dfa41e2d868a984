"""Bounded-control minimum effort (paper Section IV, comment 3; Ben-Itzhak and Karniel).

``bounded_effort`` minimises ``J = 1/2 int_0^T (d^m x / dt^m)^2 dt`` (m = ``cost_order`` <
n = ``order``) for the n-th order integrator ``x^(n) = u`` with ``|u| <= max_control``, rest to
rest, for a given duration ``T >= T_min`` (T_min of eq. 42). With m = n - 1 this is the
generalised minimum-acceleration model of comment 3 (n = 3: minimum acceleration with bounded
jerk). At ``T = T_min`` the answer is the minimum-time (bang-bang) movement; above it the
optimum has singular arcs strictly inside the bounds.

The mathematics and every check live in the compiled core (``reachplan-core``, module
``bounded_effort``): an exact zero-order-hold discretisation, a QP solved by Clarabel, an
active-set refinement to the exact discrete optimum and an exact end state. The method and
its accuracy are described in ``docs/minimum-time.md`` (section "Bounded-control minimum
effort").
"""

from __future__ import annotations

import numbers

import numpy as np

from . import _core, _validation
from .exceptions import ArgumentTypeError, InvalidArgumentError
from .trajectory import Trajectory

__all__ = ["bounded_effort", "MAX_ORDER"]

MAX_ORDER: int = _core.BOUNDED_EFFORT_MAX_ORDER
"""Largest order of :func:`bounded_effort`: every (order, cost_order) pair up to it is tested
(at 1.05, 1.5 and 3 T_min); from order 6 the QP (Hilbert-like per-piece Gram matrices,
chains of n integrators) defeats the interior-point method for some cost orders."""

_LARGEST_COUNT = 2 ** 64 - 1
"""The largest integer the core's unsigned counts (order, cost_order, intervals) hold."""


def _reals(name: str, value) -> tuple[list[float], bool]:
    """A real scalar or a 1-D sequence of reals as ``(floats, is_scalar)``; the values
    themselves (finite, positive, how many) are checked by the core."""
    kind = type(value)
    if kind is float or kind is int:
        return [_validation.real(name, value)], True
    if value is None or isinstance(value, str):
        raise ArgumentTypeError(
            f"{name} must be a real number or a sequence of real numbers, got {value!r}", name)
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
        return [_validation.real(name, value)], True
    try:
        array = np.asarray(value)
    except Exception as error:  # ragged nested sequences and the like
        raise ArgumentTypeError(
            f"{name} must be a real number or a 1-D sequence of real numbers, got {value!r}",
            name) from error
    if array.dtype.kind not in "iuf":
        raise ArgumentTypeError(
            f"{name} must hold real numbers, got {value!r} (dtype {array.dtype})", name)
    if array.ndim == 0:
        return [_validation.real(name, array)], True
    if array.ndim != 1:
        raise InvalidArgumentError(
            f"{name} must be a scalar or a 1-D vector, got shape {array.shape}", name)
    return array.astype(float).tolist(), False


def _count(name: str, value, *, integral_float: bool = False) -> int:
    """An integer for one of the core's unsigned counts (``integral_float``: 3.0 is 3)."""
    if integral_float and isinstance(value, (float, np.floating)):
        if not float(value).is_integer():
            raise InvalidArgumentError(
                f"{name} must be an integer, got {value!r} (there is no fractional {name})",
                name)
        value = int(value)
    number = _validation.integer(name, value)
    if not 0 <= number <= _LARGEST_COUNT:
        raise InvalidArgumentError(
            f"{name} must be a non-negative integer below 2**64, got {number}", name)
    return number


def bounded_effort(start, end, duration, *, order=3, cost_order=None, max_control,
                   start_time=0.0, intervals=1000):
    """Minimise ``1/2 int (d^m x/dt^m)^2 dt`` subject to ``|d^n x/dt^n| <= max_control``.

    Parameters
    ----------
    start, end : float or array_like of shape (dims,)
        Positions at the two ends (m); each axis is planned on its own (the cost and the
        bounds separate), so a vector movement need not be a straight line. A scalar with a
        vector is the same value on every axis.
    duration : float
        Movement time T, s; at least the minimum time T_min (eq. 42) of every axis.
    order : int, optional
        Order n >= 2 of the integrator whose n-th derivative is bounded (default 3, jerk),
        up to :data:`MAX_ORDER`.
    cost_order : int, optional
        Order m of the minimised derivative, 1 <= m < n; default n - 1 (comment 3: minimum
        acceleration for n = 3).
    max_control : float or array_like of shape (dims,)
        Bound U on ``|x^(n)|``, m/s**n, a scalar (every axis) or one per axis.
    start_time : float, optional
        Time of the start, s.
    intervals : int, optional
        Number of zero-order-hold control pieces, 4 n to 100000 (default 1000).

    Returns
    -------
    Trajectory
        A piecewise polynomial (one piece per control interval, per axis). ``cost()`` is
        ``1/2 sum_d int (x_d^(m))^2 dt``, computed exactly from the pieces. At
        ``T = T_min`` (to 1e-12 relative) it is the minimum-time trajectory.

    Raises
    ------
    InvalidArgumentError
        An argument outside its documented range (the message names it, the requirement and
        the value); :class:`~reachplan.exceptions.TooLargeError` for more than 100000
        intervals.
    ArgumentTypeError
        An argument of the wrong type (``intervals=100.5``, ``start="a"``).
    InfeasibleError
        ``duration < T_min`` (the message gives T_min).
    IllConditionedError
        ``order`` above :data:`MAX_ORDER`, or a solve that cannot meet the end state to
        1e-10 of its scale (e.g. ``duration`` so close above T_min that Clarabel stalls).
    """
    start_values, start_scalar = _reals("start", start)
    end_values, end_scalar = _reals("end", end)
    if start_scalar and not end_scalar:
        start_values = start_values * len(end_values)
    elif end_scalar and not start_scalar:
        end_values = end_values * len(start_values)
    bounds = [] if max_control is None else _reals("max_control", max_control)[0]
    duration = _validation.real("duration", duration)
    start_time = _validation.real("start_time", start_time)
    n = _count("order", order, integral_float=True)
    m = None if cost_order is None else _count("cost_order", cost_order)
    core, m = _core.bounded_effort_plan(start_values, end_values, start_time, duration, n, m,
                                        bounds, _count("intervals", intervals))
    parameters = {"start": start, "end": end, "duration": duration, "order": order,
                  "cost_order": cost_order, "max_control": max_control,
                  "start_time": start_time, "intervals": intervals}
    criterion = (f"1/2 int_0^T (d^{m} x / dt^{m})^2 dt subject to |d^{n} x / dt^{n}| <= "
                 f"max_control")
    return Trajectory(core, scalar=start_scalar and end_scalar, model="bounded_effort",
                      parameters=parameters, criterion=criterion)
