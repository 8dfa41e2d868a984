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

import numpy as np

from . import _core, _validation
from .exceptions import InvalidArgumentError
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
            raise InvalidArgumentError(
                f"max_control must be positive and finite, got {value!r}", "max_control")
    return values


def switch_fractions(order: int) -> np.ndarray:
    """The normalised switching times ``tau_i = sin^2(pi i / (2 order))``, i = 0..order
    (eq. 38), each correctly rounded (computed in double-double); read-only, shape (order+1,).
    """
    values = np.array(_core.minimum_time_switch_fractions(_order(order)))
    values.setflags(write=False)
    return values


class MinimumTimeTrajectory(Trajectory):
    """A :class:`~reachplan.Trajectory` of the minimum-time model, with its bang-bang data.

    Extra read-only attributes: :attr:`order`, :attr:`switch_times` (absolute, s, all n+1
    instants t_0..t_n), :attr:`control_signs` (sign of ``x^(n)`` on each interval),
    :attr:`max_control` (the bound per axis: given, or the smallest achieving the given
    duration) and :attr:`control_magnitude` (``|x^(n)|`` on every interval; equals
    :attr:`max_control` on the limiting axis, is smaller on the others).
    """

    __slots__ = ("_order", "_fractions", "_bounds", "_magnitudes", "_signs")

    def __init__(self, core, *, scalar, model, parameters, criterion, order, fractions,
                 bounds, magnitudes, signs):
        super().__init__(core, scalar=scalar, model=model, parameters=parameters,
                         criterion=criterion)
        set_ = object.__setattr__
        set_(self, "_order", order)
        set_(self, "_fractions", fractions)
        set_(self, "_bounds", bounds)
        set_(self, "_magnitudes", magnitudes)
        set_(self, "_signs", signs)

    def _per_axis(self, values):
        if self._scalar:
            return float(values[0])
        array = np.array(values if len(values) == self.dims else values * self.dims)
        array.setflags(write=False)
        return array

    @property
    def order(self) -> int:
        """Order n of the integrator (number of bang-bang intervals)."""
        return self._order

    @property
    def switch_times(self) -> np.ndarray:
        """The n+1 switching instants ``t_0 = start_time, ..., t_n = end_time`` (eq. 43), s;
        read-only array of shape (n+1,)."""
        times = self.start_time + self.duration * np.array(self._fractions)
        times[0], times[-1] = self.start_time, self.end_time
        times.setflags(write=False)
        return times

    @property
    def switch_fractions(self) -> np.ndarray:
        """Normalised switching times ``tau_i = sin^2(pi i / 2n)``, shape (n+1,)."""
        values = np.array(self._fractions)
        values.setflags(write=False)
        return values

    @property
    def control_signs(self) -> np.ndarray:
        """Sign of ``x^(n)`` on each of the n intervals, read-only: shape (n,) for a 1-D
        movement, (n, dims) otherwise (0 on an axis that does not move)."""
        pattern = np.where(np.arange(self._order) % 2 == 0, 1.0, -1.0)
        if self._scalar:
            signs = pattern * self._signs[0]
        else:
            signs = np.outer(pattern, self._signs)
        signs.setflags(write=False)
        return signs

    @property
    def max_control(self):
        """The bound on ``|x^(n)|`` per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._bounds)

    @property
    def control_magnitude(self):
        """``|x^(n)|`` on every interval per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._magnitudes)

    def __repr__(self) -> str:
        return (f"<MinimumTimeTrajectory order={self._order} duration={self.duration:.6g} s "
                f"{self._model}({', '.join(f'{k}={v!r}' for k, v in self._parameters.items())})>")


def minimum_time(start, end, *, order=3, max_control=None, duration=None, start_time=0.0):
    """Plan the rest-to-rest minimum-time movement with ``|d^n x / dt^n| <= max_control``.

    Parameters
    ----------
    start, end : float or array_like of shape (dims,)
        Positions at the start and at the end (any length unit, m below); they must differ.
        Vectors give a straight line synchronised to the slowest axis: every axis follows the
        same normalised profile, the bound is met on the limiting axis and respected on the
        others.
    order : int, optional
        Order n of the integrator (1 velocity, 2 acceleration, 3 jerk (default), 4 snap, ...),
        1..:data:`MAX_ORDER`.
    max_control : float or array_like of shape (dims,), optional
        Bound U on ``|x^(n)|``, m/s**n: a scalar (every axis) or one per axis.
    duration : float, optional
        Movement time T, s, instead of ``max_control``: gives the smallest bound achieving it
        (per axis, ``2^(2(n-1)) (n-1)! |L_d| / T^n``). Exactly one of the two is required.
    start_time : float, optional
        Time of the start, s.

    Returns
    -------
    MinimumTimeTrajectory
        ``cost()`` is the duration (criterion (31)); ``switch_times``, ``control_signs``,
        ``max_control`` and ``control_magnitude`` describe the bang-bang control.

    Raises
    ------
    InvalidArgumentError
        Bad bound or duration, both or neither given, order < 1, start == end (a zero-length
        movement takes no time: there is no trajectory to return).
    IllConditionedError
        ``order`` above :data:`MAX_ORDER`.
    """
    start_values, end_values, scalar = _validation.start_and_end(start, end)
    if type(start_time) is not float:
        start_time = _validation.finite("start_time", start_time)
    n = _order(order)
    if (max_control is None) == (duration is None):
        given = "both" if max_control is not None else "neither"
        raise InvalidArgumentError(
            f"max_control or duration must be given (exactly one of them), got {given}: "
            f"max_control={max_control!r}, duration={duration!r}", "max_control")
    if max_control is not None:
        bounds = _bounds(max_control, len(start_values))
        core, fractions, used, magnitudes = _core.minimum_time_plan(
            start_values, end_values, start_time, n, bounds, None)
    else:
        if type(duration) is not float:
            duration = _validation.real("duration", duration)
        if not (math.isfinite(duration) and duration > 0.0):
            raise InvalidArgumentError(f"duration must be positive and finite, got {duration!r}",
                                       "duration")
        core, fractions, used, magnitudes = _core.minimum_time_plan(
            start_values, end_values, start_time, n, None, duration)
    signs = [float(np.sign(b - a)) for a, b in zip(start_values, end_values)]
    parameters = {"start": start, "end": end, "order": order, "max_control": max_control,
                  "duration": duration, "start_time": start_time}
    return MinimumTimeTrajectory(core, scalar=scalar, model="minimum_time",
                                 parameters=parameters, criterion=_CRITERION, order=n,
                                 fractions=fractions, bounds=used, magnitudes=magnitudes,
                                 signs=signs)
