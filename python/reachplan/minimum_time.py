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
from .trajectory import Trajectory

__all__ = ["minimum_time", "MinimumTimeTrajectory", "switch_fractions", "MAX_ORDER"]

MAX_ORDER: int = _core.MINIMUM_TIME_MAX_ORDER
"""Largest order of the minimum-time model within the accuracy contract."""

_CRITERION = "T = int_0^T dt (the movement time, s)"


def switch_fractions(order) -> np.ndarray:
    """The normalised switching times ``tau_i = sin^2(pi i / (2 order))``, i = 0..order
    (eq. 38), each correctly rounded (computed in double-double); read-only, shape (order+1,).
    """
    values = np.array(_core.minimum_time_switch_fractions(order))
    values.setflags(write=False)
    return values


def _readonly(values) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


class MinimumTimeTrajectory(Trajectory):
    """A :class:`~reachplan.Trajectory` of the minimum-time model, with its bang-bang data.

    Extra read-only attributes: :attr:`order`, :attr:`switch_times` (absolute, s, all n+1
    instants t_0..t_n), :attr:`switch_fractions`, :attr:`control_signs` (sign of ``x^(n)`` on
    each interval), :attr:`max_control` (the bound per axis: given, or the smallest achieving
    the given duration) and :attr:`control_magnitude` (``|x^(n)|`` on every interval; equals
    :attr:`max_control` on the limiting axis, is smaller on the others).

    Build it with :func:`minimum_time`.
    """

    __slots__ = ()

    def _peak(self) -> tuple[float, float]:
        """(time, speed) of the largest speed: at T/2 exactly (the velocity of the symmetric
        bang-bang movement rises on [0, T/2]; verified for every order up to MAX_ORDER)."""
        middle = self.start_time + 0.5 * self.duration
        return middle, float(np.linalg.norm(np.atleast_1d(self(middle, 1))))

    def _per_axis(self, values):
        if self.is_scalar:
            return float(values[0])
        return _readonly(values)

    @property
    def order(self) -> int:
        """Order n of the integrator (number of bang-bang intervals)."""
        return self._core.order

    @property
    def switch_fractions(self) -> np.ndarray:
        """Normalised switching times ``tau_i = sin^2(pi i / 2n)``, read-only, shape (n+1,)."""
        return _readonly(self._core.bang_bang[0])

    @property
    def switch_times(self) -> np.ndarray:
        """The n+1 switching instants ``t_0 = start_time, ..., t_n = end_time`` (eq. 43), s;
        read-only array of shape (n+1,)."""
        times = self.start_time + self.duration * np.array(self._core.bang_bang[0])
        times[0], times[-1] = self.start_time, self.end_time
        times.setflags(write=False)
        return times

    @property
    def control_signs(self) -> np.ndarray:
        """Sign of ``x^(n)`` on each of the n intervals, read-only: shape (n,) for a 1-D
        movement, (n, dims) otherwise (0 on an axis that does not move)."""
        order = self.order
        direction = np.sign(np.atleast_1d(self.end) - np.atleast_1d(self.start))
        pattern = np.where(np.arange(order) % 2 == 0, 1.0, -1.0)
        result = pattern * direction[0] if self.is_scalar else np.outer(pattern, direction)
        result.setflags(write=False)
        return result

    @property
    def max_control(self):
        """The bound on ``|x^(n)|`` per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._core.bang_bang[1])

    @property
    def control_magnitude(self):
        """``|x^(n)|`` on every interval per axis, m/s**n (float for a 1-D movement)."""
        return self._per_axis(self._core.bang_bang[2])

    def __repr__(self) -> str:
        return (f"<MinimumTimeTrajectory order={self.order} duration={self.duration:.6g} s "
                f"{self.model}({', '.join(f'{k}={v!r}' for k, v in self._parameters.items())})>")


_plan = _core.minimum_time
_new = object.__new__
_set_core = Trajectory._core.__set__
_set_description = Trajectory._description.__set__
_NAMES = ("start", "end", "order", "max_control", "duration", "start_time")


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
        1..``MAX_ORDER`` (30).
    max_control : float or array_like of shape (dims,), optional
        Bound U on ``|x^(n)|``, m/s**n: a scalar (every axis) or one per axis.
    duration : float, optional
        Movement time T, s, instead of ``max_control``: gives the smallest bound achieving it
        (per axis, ``2^(2(n-1)) (n-1)! |L_d| / T^n``). Exactly one of the two is required.
    start_time : float, optional
        Time of the start, s (default 0).

    Returns
    -------
    MinimumTimeTrajectory
        ``cost()`` is the duration (criterion (31)); ``switch_times``, ``control_signs``,
        ``max_control`` and ``control_magnitude`` describe the bang-bang control.

    Raises
    ------
    InvalidArgumentError
        Bad bound or duration, both or neither given, order < 1 or not an integer,
        start == end (a zero-length movement takes no time: there is no trajectory).
    IllConditionedError
        ``order`` above ``MAX_ORDER``.
    """
    core = _plan(start, end, order, max_control, duration, start_time)
    self = _new(MinimumTimeTrajectory)
    _set_core(self, core)
    _set_description(self, ("minimum_time", _NAMES,
                            (start, end, order, max_control, duration, start_time)))
    return self
