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

_plan_beta = _core.beta_profile


# The planners are the binding's functions themselves (their signatures and docstrings are
# declared with them in crates/reachplan-python/src/minimum_effort.rs): one call from Python to
# the core, which checks every argument.
minimum_effort = _core.minimum_effort
minimum_jerk = _core.minimum_jerk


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
