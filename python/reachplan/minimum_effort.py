"""The minimum-effort family (paper Section II).

``minimum_effort`` minimises ``J = 1/2 int_0^T (d^n x / dt^n)^2 dt`` (eq. 1) for the n-th order
integrator. Rest to rest, the normalised solution is the regularized incomplete Beta function
``I_s(n, n)`` (eq. 16) with ``s = (t - start_time) / duration``; with arbitrary boundary states it is
the polynomial of degree ``2n - 1`` fixed by the ``2n`` boundary values (eq. 5). Computations use
the Bernstein (Hermite-data) form, never monomial coefficients or the Hilbert inverse
(docs/notation.md).

A real (fractional) order ``a`` gives the profile ``I_s(a, a)`` (Fig. 2): a smooth interpolation
of the integer family. It minimises ``int xdot^2 / (s (1 - s))^(a - 1) ds`` — not the
Riemann-Liouville fractional analogue of (1), whose minimiser is asymmetric and cheaper — and
its derivatives of order above ``a`` are singular at the two ends.

Every argument is checked by the Rust core (``reachplan._core``); this module only names them.
"""

from __future__ import annotations

from . import _core

__all__ = ["minimum_effort", "minimum_jerk", "beta_profile", "MAX_ORDER",
           "MAX_BOUNDARY_STATE_ORDER"]

MAX_ORDER: int = _core.MAX_ORDER
"""Largest integer order of :func:`minimum_effort` (100)."""

MAX_BOUNDARY_STATE_ORDER: int = _core.MAX_BOUNDARY_STATE_ORDER
"""Largest order that takes non-rest boundary states (``initial``/``final``); beyond it
:func:`minimum_effort` raises :class:`~reachplan.exceptions.IllConditionedError` (see
docs/accuracy.md)."""

_plan = _core.minimum_effort
_plan_beta = _core.beta_profile


def minimum_effort(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0):
    """Plan the movement minimising the integral of the squared ``order``-th derivative.

    Parameters
    ----------
    start, end : float, array_like of shape (dims,), natural or weighted
        Positions at ``start_time`` and ``start_time + duration`` (any length unit, m below).
        Scalars give a 1-D movement; vectors a straight line with the same normalised profile
        on every axis (unless boundary states say otherwise). ``reachplan.natural`` or
        ``reachplan.weighted(target, weight)`` make the position free or soft (Section III).
    duration : float
        Movement time T > 0, s.
    order : int or float, optional
        Order n of the criterion: 1 constant velocity, 2 minimum acceleration, 3 minimum jerk
        (default), 4 minimum snap, ... up to ``MAX_ORDER``. A non-integer order >= 1 gives
        the fractional profile ``I_s(n, n)`` (rest to rest only).
    initial, final : sequence, optional
        Time derivatives 1..order-1 at the start and at the end: ``[velocity, acceleration,
        ...]`` in m/s, m/s**2, ...; each entry a scalar (every axis) or one value per axis.
        Omitted trailing entries are zero; ``None`` means at rest. Non-rest states need an
        integer order up to ``MAX_BOUNDARY_STATE_ORDER`` (20; above it IllConditionedError).
        Any entry may be ``reachplan.natural`` (free, settled by the optimisation) or
        ``reachplan.weighted(target, weight)`` (soft, criterion 26); a
        ``reachplan.weighted_state(...)`` gives a matrix weight over several orders. Then the
        result is a :class:`~reachplan.BoundaryTrajectory`: ``cost()`` is the full criterion
        (26) and ``boundary_weights`` the normalised weights ``wbar_i = w_i T^(2n-1-2i)``
        (docs/boundary-conditions.md).
    start_time : float, optional
        Time of the start, s (default 0).

    Returns
    -------
    Trajectory or BoundaryTrajectory
        ``cost()`` is ``1/2 int (x^(n))^2 dt`` summed over axes (integer order), or the
        weighted-velocity criterion ``1/2 int xdot^2 / (s (1-s))^(n-1) dt`` that a fractional
        profile minimises.

    Raises
    ------
    InvalidArgumentError, IllPosedProblemError, IllConditionedError, ArgumentTypeError
        For bad input, naming the argument, the requirement and the value.
    """
    return _plan("minimum_effort", start, end, duration, order, initial, final, start_time)


def minimum_jerk(start, end, duration, *, initial=None, final=None, start_time=0.0):
    """The minimum-jerk movement (Flash and Hogan): :func:`minimum_effort` with order 3.

    Parameters
    ----------
    start, end : float or array_like of shape (dims,)
        Positions at ``start_time`` and ``start_time + duration``.
    duration : float
        Movement time T > 0, s.
    initial, final : sequence, optional
        ``[velocity, acceleration]`` at the two ends (m/s, m/s**2; default: at rest); each
        entry a scalar or one value per axis (or natural / weighted entries).
    start_time : float, optional
        Time of the start, s (default 0).

    Returns
    -------
    Trajectory
        ``cost()`` is ``1/2 int (d^3 x / dt^3)^2 dt``.
    """
    return _plan("minimum_jerk", start, end, duration, 3, initial, final, start_time)


def beta_profile(start, end, duration, *, a, b, start_time=0.0):
    """The asymmetric Beta profile of eq. 17: ``x = start + (end - start) I_s(a, b)``.

    ``a`` and ``b`` (real, >= 1) are the numbers of boundary conditions at the start and at
    the end: the speed peaks at ``s = (a - 1) / (a + b - 2)``, so ``a < b`` skews it early. With
    ``a = b = n`` it reproduces the rest-to-rest minimum-effort model of order n. It minimises
    nothing of the form (1) (paper Sec. II, comment 3); ``cost()`` is the weighted-velocity
    criterion ``1/2 int xdot^2 / (s^(a-1) (1-s)^(b-1)) dt = 1/2 L^2 / (T B(a, b))`` that it does
    minimise.

    Parameters
    ----------
    start, end : float or array_like of shape (dims,)
        Positions at the two ends (m).
    duration : float
        Movement time T > 0, s.
    a, b : float
        Shapes >= 1 (docs/accuracy.md gives the range of the accuracy contract).
    start_time : float, optional
        Time of the start, s.
    """
    return _plan_beta(start, end, duration, a, b, start_time)
