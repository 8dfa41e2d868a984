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

import math
from types import MappingProxyType

import numpy as np

from . import _core, _validation
from .exceptions import IllConditionedError, InvalidArgumentError
from .trajectory import Trajectory

__all__ = ["minimum_time", "MinimumTimeTrajectory", "switch_fractions", "MAX_ORDER"]

MAX_ORDER: int = _core.MINIMUM_TIME_MAX_ORDER
"""Largest order of the minimum-time model within the accuracy contract."""

_CRITERION = "T = int_0^T dt (the movement time, s)"


def _order(order) -> int:
    """An integer order >= 1 (an integral float such as 3.0 is accepted)."""
    if type(order) is int and 1 <= order:
        return order
    if isinstance(order, float) and order.is_integer() and order >= 1:
        return int(order)
    if isinstance(order, (float, np.floating)) and not float(order).is_integer():
        raise InvalidArgumentError(
            f"order must be an integer >= 1 (the minimum-time model has no fractional order), "
            f"got {order!r}", "order")
    return _validation.integer("order", order, minimum=1)


def _bounds(value, dims: int) -> list[float]:
    """max_control: a positive finite scalar (every axis) or one per axis."""
    if type(value) is float or type(value) is int:
        number = float(value)
        if not (math.isfinite(number) and number > 0.0):
            raise InvalidArgumentError(
                f"max_control must be positive and finite, got {number!r}", "max_control")
        return [number]
    values, scalar = _validation.position("max_control", value)
    if not scalar and len(values) != dims:
        raise InvalidArgumentError(
            f"max_control must be a scalar or have one bound per axis ({dims}), got "
            f"{len(values)} values", "max_control")
    for v in values:
        if not v > 0.0:
            shown = v if scalar else values
            raise InvalidArgumentError(
                f"max_control must be positive and finite, got {shown!r}", "max_control")
    return values


def _checked_order(order) -> int:
    n = _order(order)
    if n > MAX_ORDER:
        raise IllConditionedError(
            f"order must be at most {MAX_ORDER} for the minimum-time model (the accuracy "
            f"contract is verified up to {MAX_ORDER}), got {n}", "order")
    return n


def switch_fractions(order: int) -> np.ndarray:
    """The normalised switching times ``tau_i = sin^2(pi i / (2 order))``, i = 0..order
    (eq. 38), each correctly rounded (computed in double-double); read-only, shape (order+1,).
    """
    values = np.array(_fractions(_checked_order(order)))
    values.setflags(write=False)
    return values


_FRACTIONS: dict = {}


def _fractions(order: int) -> tuple:
    """Cached switching fractions of an order."""
    values = _FRACTIONS.get(order)
    if values is None:
        values = _FRACTIONS[order] = tuple(_core.minimum_time_switch_fractions(order))
    return values


_PARAMETER_NAMES = ("start", "end", "order", "max_control", "duration", "start_time")


class MinimumTimeTrajectory(Trajectory):
    """A :class:`~reachplan.Trajectory` of the minimum-time model, with its bang-bang data.

    Extra read-only attributes: :attr:`order`, :attr:`switch_times` (absolute, s, all n+1
    instants t_0..t_n), :attr:`switch_fractions`, :attr:`control_signs` (sign of ``x^(n)`` on
    each interval), :attr:`max_control` (the bound per axis: given, or the smallest achieving
    the given duration) and :attr:`control_magnitude` (``|x^(n)|`` on every interval; equals
    :attr:`max_control` on the limiting axis, is smaller on the others).

    Build it with :func:`minimum_time`.
    """

    # No slots of its own: the bang-bang data of a movement planned in Python is kept by the
    # compiled base class (``_extra``), so that instances stay outside the cyclic garbage
    # collector (cheaper to create and free on the planning hot path).
    __slots__ = ()

    def __init__(self, *args, **kwargs):
        # Instances come from CoreTrajectory.__new__ in _trajectory below, or from the
        # compiled fast path of minimum_time.
        pass

    def _bang_bang(self) -> tuple:
        """(order, bound per axis, |x^(n)| per axis, direction per axis)."""
        info = self._extra
        if info is None:
            # Planned by the compiled fast path: a 1-D movement with a given bound, which is
            # then the limiting axis (|x^(n)| equals the bound).
            parameters = self.parameters
            bound = (float(parameters["max_control"]),)
            direction = 1.0 if parameters["end"] > parameters["start"] else -1.0
            return (parameters["order"], bound, bound, (direction,))
        return info

    def _peak(self) -> tuple[float, float]:
        """(time, speed) of the largest speed: at T/2 exactly (the velocity of the symmetric
        bang-bang movement rises on [0, T/2]; verified for every order up to MAX_ORDER)."""
        middle = self.start_time + 0.5 * self.duration
        velocity = self._core.evaluate_point(middle, 1)
        return middle, float(np.linalg.norm(velocity))

    def _per_axis(self, values):
        if self._scalar:
            return float(values[0])
        array = np.array(values if len(values) == self.dims else list(values) * self.dims,
                         dtype=float)
        array.setflags(write=False)
        return array

    @property
    def order(self) -> int:
        """Order n of the integrator (number of bang-bang intervals)."""
        return self._bang_bang()[0]

    @property
    def switch_fractions(self) -> np.ndarray:
        """Normalised switching times ``tau_i = sin^2(pi i / 2n)``, read-only, shape (n+1,)."""
        values = np.array(_fractions(self._bang_bang()[0]))
        values.setflags(write=False)
        return values

    @property
    def switch_times(self) -> np.ndarray:
        """The n+1 switching instants ``t_0 = start_time, ..., t_n = end_time`` (eq. 43), s;
        read-only array of shape (n+1,)."""
        times = self.start_time + self.duration * np.array(_fractions(self._bang_bang()[0]))
        times[0], times[-1] = self.start_time, self.end_time
        times.setflags(write=False)
        return times

    @property
    def control_signs(self) -> np.ndarray:
        """Sign of ``x^(n)`` on each of the n intervals, read-only: shape (n,) for a 1-D
        movement, (n, dims) otherwise (0 on an axis that does not move)."""
        order, _, _, signs = self._bang_bang()
        pattern = np.where(np.arange(order) % 2 == 0, 1.0, -1.0)
        result = pattern * signs[0] if self._scalar else np.outer(pattern, signs)
        result.setflags(write=False)
        return result

    @property
    def max_control(self):
        """The bound on ``|x^(n)|`` per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._bang_bang()[1])

    @property
    def control_magnitude(self):
        """``|x^(n)|`` on every interval per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._bang_bang()[2])

    def __repr__(self) -> str:
        return (f"<MinimumTimeTrajectory order={self._bang_bang()[0]} duration={self.duration:.6g} s "
                f"{self.model}({', '.join(f'{k}={v!r}' for k, v in self.parameters.items())})>")


# The object is made by the compiled base class's constructor, which keeps the bang-bang
# data (Trajectory forbids attribute assignment).
_new = _core.CoreTrajectory.__new__


def _trajectory(core, scalar, parameters, info) -> MinimumTimeTrajectory:
    return _new(MinimumTimeTrajectory, core, scalar=scalar, model="minimum_time",
                parameters=dict(zip(_PARAMETER_NAMES, parameters)), criterion=_CRITERION,
                extra=info)




def _minimum_time(start, end, *, order=3, max_control=None, duration=None, start_time=0.0):
    """The validating implementation behind :func:`minimum_time` (same parameters, result
    and errors; its docstring lives with the compiled entry point,
    crates/reachplan-python/src/minimum_time.rs)."""
    parameters = (start, end, order, max_control, duration, start_time)
    start_values, end_values, scalar = _validation.start_and_end(start, end)
    start_time = _validation.finite("start_time", start_time)
    n = _checked_order(order)
    if (max_control is None) == (duration is None):
        given = "both" if max_control is not None else "neither"
        raise InvalidArgumentError(
            f"max_control or duration must be given (exactly one of them), got {given}: "
            f"max_control={max_control!r}, duration={duration!r}", "max_control")
    if max_control is not None:
        bounds = _bounds(max_control, len(start_values))
        core, _, used, magnitudes = _core.minimum_time_plan(
            start_values, end_values, start_time, n, bounds, None)
    else:
        duration = _validation.real("duration", duration)
        if not (math.isfinite(duration) and duration > 0.0):
            raise InvalidArgumentError(f"duration must be positive and finite, got {duration!r}",
                                       "duration")
        core, _, used, magnitudes = _core.minimum_time_plan(
            start_values, end_values, start_time, n, None, duration)
    signs = tuple(1.0 if b > a else (-1.0 if b < a else 0.0)
                  for a, b in zip(start_values, end_values))
    return _trajectory(core, scalar, parameters, (n, tuple(used), tuple(magnitudes), signs))


# The public entry point is compiled: a 1-D movement with a bound given by plain numbers is
# planned without running Python code (it instantiates MinimumTimeTrajectory directly); every
# other call goes to _minimum_time above. Its docstring lives in
# crates/reachplan-python/src/minimum_time.rs.
minimum_time = _core.minimum_time
_core._set_minimum_time_class(MinimumTimeTrajectory)
