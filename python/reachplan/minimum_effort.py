"""The minimum-effort family (paper Section II).

``minimum_effort`` minimises ``J = 1/2 int_0^T (d^n x / dt^n)^2 dt`` (eq. 1) for the n-th order
integrator. Rest to rest, the normalised solution is the regularized incomplete Beta function
``I_s(n, n)`` (eq. 16) with ``s = (t - start_time) / duration``; with arbitrary boundary states it is
the polynomial of degree ``2n - 1`` fixed by the ``2n`` boundary values (eq. 5). Computations use
the Bernstein (Hermite-data) form, never monomial coefficients or the Hilbert inverse (NOTES.md).

A real (fractional) order ``a`` gives the profile ``I_s(a, a)`` (Fig. 2): a smooth interpolation
of the integer family. It minimises ``int xdot^2 / (s (1 - s))^(a - 1) ds`` — not the
Riemann-Liouville fractional analogue of (1), whose minimiser is asymmetric and cheaper — and
its derivatives of order above ``a`` are singular at the two ends.
"""

from __future__ import annotations

import math

from . import _core, _validation
from . import boundary as _boundary
from .exceptions import InvalidArgumentError
from .trajectory import Trajectory

__all__ = ["minimum_effort", "minimum_jerk", "beta_profile", "MAX_ORDER",
           "MAX_BOUNDARY_STATE_ORDER"]

MAX_ORDER: int = _core.MAX_ORDER
"""Largest supported order (integer or real)."""

MAX_BOUNDARY_STATE_ORDER: int = _core.MAX_BOUNDARY_STATE_ORDER
"""Largest order that takes non-rest boundary states (``initial``/``final``); beyond it
:func:`minimum_effort` raises :class:`~reachplan.exceptions.IllConditionedError` (see
docs/accuracy.md)."""


def _order(order) -> tuple[int | None, float]:
    """(integer order or None, real order) after validation."""
    if type(order) is int:
        value = order
    else:
        value = _validation.real("order", order)
        if math.isnan(value):
            raise InvalidArgumentError(f"order must be a real number >= 1, got {value!r}", "order")
    if not 1 <= value <= MAX_ORDER:
        raise InvalidArgumentError(
            f"order must be a number from 1 to {MAX_ORDER}, got {order!r}", "order"
        )
    if float(value).is_integer():
        return int(value), float(value)
    return None, float(value)


def _states(name: str, value, order: int, dims: int) -> list[list[float]]:
    """Boundary derivatives 1..order-1 as rows of one value per axis (trailing zeros
    omitted)."""
    if value is None:
        return []
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        value = [value]
    entries = list(value)
    if len(entries) > order - 1:
        raise InvalidArgumentError(
            f"{name} must give at most order - 1 = {order - 1} derivatives (1..{order - 1}), "
            f"got {len(entries)}",
            name,
        )
    return [_validation.boundary_vector(f"{name}[{i}]", entry, dims) for i, entry in enumerate(entries)]


def _minimum_effort(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0):
    """The validating implementation behind :func:`minimum_effort` (same parameters, result
    and errors; its docstring lives with the compiled entry point,
    crates/reachplan-python/src/minimum_effort.rs)."""
    if _boundary.uses_boundary_conditions(start, end, initial, final):
        parameters = {"start": start, "end": end, "duration": duration, "order": order,
                      "initial": initial, "final": final, "start_time": start_time}
        return _boundary.plan(start, end, duration, order=order, initial=initial, final=final,
                              start_time=start_time, parameters=parameters)
    start_values, end_values, scalar = _validation.start_and_end(start, end)
    duration = _validation.positive("duration", duration)
    start_time = _validation.finite("start_time", start_time)
    integer_order, real_order = _order(order)
    dims = len(start_values)
    parameters = {"start": start, "end": end, "duration": duration, "order": order,
                  "start_time": start_time}
    if integer_order is None:
        for name, value in (("initial", initial), ("final", final)):
            states = _states(name, value, math.ceil(real_order), dims)
            if any(v != 0.0 for row in states for v in row):
                raise InvalidArgumentError(
                    f"{name} must be None (at rest) for a non-integer order, got {value!r} "
                    f"with order={real_order!r}: only integer orders take boundary states",
                    name,
                )
        core = _core.minimum_effort_fractional(start_values, end_values, start_time, duration,
                                               real_order)
        criterion = (f"1/2 int_0^T xdot^2 / (s (1 - s))^{real_order - 1:g} dt, s = t/T "
                     f"(the criterion I_s({real_order:g}, {real_order:g}) minimises)")
        return Trajectory(core, scalar=scalar, model="minimum_effort", parameters=parameters,
                          criterion=criterion)
    if initial is None and final is None:
        core = _core.minimum_effort_rest_to_rest(start_values, end_values, start_time, duration,
                                                 integer_order)
    else:
        parameters.update(initial=initial, final=final)
        core = _core.minimum_effort_boundary_states(
            start_values, end_values, start_time, duration, integer_order,
            _states("initial", initial, integer_order, dims),
            _states("final", final, integer_order, dims),
        )
    criterion = f"1/2 int_0^T (d^{integer_order} x / dt^{integer_order})^2 dt"
    return Trajectory(core, scalar=scalar, model="minimum_effort", parameters=parameters,
                      criterion=criterion)


def _minimum_jerk(start, end, duration, *, initial=None, final=None, start_time=0.0):
    """The minimum-jerk movement (Flash and Hogan): :func:`minimum_effort` with order 3
    (the validating implementation behind :func:`minimum_jerk`).

    ``initial`` and ``final`` are ``[velocity, acceleration]`` at the two ends (default: at rest).
    """
    return _minimum_effort(start, end, duration, order=3, initial=initial, final=final,
                           start_time=start_time)


# The public planners are compiled entry points (reachplan._core): a 1-D rest-to-rest
# movement of integer order given by plain numbers is planned there without running Python
# code (the per-call target of issue 2: no slower than Ruckig's calculate); every other call
# goes to _minimum_effort / _minimum_jerk above. Their docstrings live in
# crates/reachplan-python/src/minimum_effort.rs.
minimum_effort = _core.minimum_effort
minimum_jerk = _core.minimum_jerk


def beta_profile(start, end, duration, *, a, b, start_time=0.0):
    """The asymmetric Beta profile of eq. 17: ``x = start + (end - start) I_s(a, b)``.

    ``a`` and ``b`` (real, >= 1) are the numbers of boundary conditions at the start and at
    the end: the speed peaks at ``s = (a - 1) / (a + b - 2)``, so ``a < b`` skews it early. With
    ``a = b = n`` it reproduces the rest-to-rest minimum-effort model of order n. It minimises
    nothing of the form (1) (paper Sec. II, comment 3°); ``cost()`` is the weighted-velocity
    criterion ``1/2 int xdot^2 / (s^(a-1) (1-s)^(b-1)) dt = 1/2 L^2 / (T B(a, b))`` that it does
    minimise.
    """
    start_values, end_values, scalar = _validation.start_and_end(start, end)
    duration = _validation.positive("duration", duration)
    start_time = _validation.finite("start_time", start_time)
    a_value = _validation.real("a", a)
    b_value = _validation.real("b", b)
    for name, value in (("a", a_value), ("b", b_value)):
        if not (math.isfinite(value) and value >= 1.0):
            raise InvalidArgumentError(f"{name} must be a finite real number >= 1, got {value!r}",
                                       name)
    core = _core.beta_profile(start_values, end_values, start_time, duration, a_value, b_value)
    parameters = {"start": start, "end": end, "duration": duration, "a": a, "b": b,
                  "start_time": start_time}
    criterion = (f"1/2 int_0^T xdot^2 / (s^{a_value - 1:g} (1 - s)^{b_value - 1:g}) dt, s = t/T "
                 f"(the criterion I_s({a_value:g}, {b_value:g}) minimises)")
    return Trajectory(core, scalar=scalar, model="beta_profile", parameters=parameters,
                      criterion=criterion)
