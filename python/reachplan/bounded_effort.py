"""Bounded-control minimum effort (paper Section IV, comment 3; Ben-Itzhak and Karniel).

``bounded_effort`` minimises ``J = 1/2 int_0^T (d^(n-1) x / dt^(n-1))^2 dt`` for the n-th
order integrator ``x^(n) = u`` with ``|u| <= max_control``, rest to rest, for a given duration
``T >= T_min`` (T_min of eq. 42): minimum acceleration with bounded jerk for n = 3. The result
is the exact optimum: bang arcs (``u = +-U``) and singular arcs (``u`` the polynomial of degree
n - 3 of the Euler-Lagrange equation), from Pontryagin's conditions solved by Newton's method.
At ``T = T_min`` the answer is the minimum-time (bang-bang) movement.

The mathematics and every check live in the compiled core (``reachplan-core``, module
``bounded_effort``). The derivation, the structures, the range and the tests are described in
``docs/bounded-effort.md``.
"""

from __future__ import annotations

from . import _core

__all__ = ["bounded_effort", "BoundedEffortTrajectory", "MAX_ORDER"]

BoundedEffortTrajectory = _core.BoundedEffortTrajectory
"""The :class:`~reachplan.Trajectory` subclass that :func:`bounded_effort` returns, with the
read-only arcs: ``switch_times`` (arc boundaries ``t_0 = start_time < ... < t_K = end_time``,
s; per axis for vector movements) and ``arc_kinds`` (``"upper"``, ``"lower"`` or
``"singular"`` per arc)."""

MAX_ORDER: int = _core.BOUNDED_EFFORT_MAX_ORDER
"""Largest order of :func:`bounded_effort` (12). Orders up to 10 are solved at every tested
duration from 1.0005 T_min to 100 T_min (an isolated other duration can fail); orders 11 and
12 at most of them (see
``docs/bounded-effort.md``), an :class:`~reachplan.exceptions.IllConditionedError`
elsewhere."""

def bounded_effort(start, end, duration, *, order=3, cost_order=None, max_control,
                   start_time=0.0, intervals=1000):
    """Minimise ``1/2 int (d^(n-1) x/dt^(n-1))^2 dt`` subject to ``|d^n x/dt^n| <= max_control``.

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
        Order m of the minimised derivative: ``order - 1`` (the default). Lower orders have
        chattering optima (Fuller's phenomenon) and are refused.
    max_control : float or array_like of shape (dims,)
        Bound U on ``|x^(n)|``, m/s**n, a scalar (every axis) or one per axis.
    start_time : float, optional
        Time of the start, s.
    intervals : int, optional
        Pieces of the discretised QP that identifies the arc structure where the
        large-duration structure fails (four times as many are tried next), 4 n to 100000
        (default 1000). It does not change an accepted result.

    Returns
    -------
    BoundedEffortTrajectory
        The exact piecewise polynomial (per axis, one polynomial per arc), with
        ``switch_times`` and ``arc_kinds``. ``cost()`` is
        ``1/2 sum_d int (x_d^(m))^2 dt`` in closed form. At ``T = T_min`` (to 1e-12 relative)
        it is the minimum-time trajectory.

    Raises
    ------
    InvalidArgumentError
        An argument outside its documented range (the message names it, the requirement and
        the value), including ``cost_order != order - 1``;
        :class:`~reachplan.exceptions.TooLargeError` for more than 100000 intervals.
    ArgumentTypeError
        An argument of the wrong type (``order=3.5``, ``start="a"``).
    InfeasibleError
        ``duration < T_min`` (the message gives T_min).
    IllConditionedError
        An (order, duration) whose arc structure is not resolved (some durations of orders
        11 and 12), or an end state missed by more than 1e-12 of its scale.
    """
    return _core.bounded_effort(start, end, duration, order, cost_order, max_control,
                                start_time, intervals)
