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

from . import _core

__all__ = ["bounded_effort", "MAX_ORDER"]

MAX_ORDER: int = _core.BOUNDED_EFFORT_MAX_ORDER
"""Largest order of :func:`bounded_effort`: every (order, cost_order) pair up to it is tested
(at 1.05, 1.5 and 3 T_min); from order 6 the QP (Hilbert-like per-piece Gram matrices,
chains of n integrators) defeats the interior-point method for some cost orders."""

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
    return _core.bounded_effort(start, end, duration, order, cost_order, max_control,
                                start_time, intervals)
