"""The trajectory object every model returns.

A :class:`Trajectory` is an immutable function of time. ``traj(t, nu=0)`` evaluates the
``nu``-th time derivative at a scalar or an array ``t`` (seconds), like scipy's curves.

Units: positions in the unit of ``start``/``end`` (call it m), times in s, the ``nu``-th
derivative in m/s**nu.

Outside ``[start_time, end_time]`` the trajectory holds its boundary state: the position stays
at its value at the nearest end and every derivative (``nu >= 1``) is zero. For a movement that
does not end at rest this makes the derivatives jump at the ends. A NaN time gives NaN.

The data and the evaluation kernels live in the Rust core; a :class:`Trajectory` is a thin
Python object over the compiled one (``reachplan._core.CoreTrajectory``), which adds what is
about Python objects: NumPy conversion, tables, plots, pickling.
"""

from __future__ import annotations

import math
import numbers
from types import MappingProxyType

import numpy as np

from . import _core
from .exceptions import ArgumentTypeError, InvalidArgumentError

__all__ = ["Trajectory", "derivative_name"]

_AXIS_NAMES = ("x", "y", "z")
_DERIVATIVE_NAMES = ("position", "velocity", "acceleration", "jerk", "snap", "crackle", "pop")


def derivative_name(nu: int) -> str:
    """``position``, ``velocity``, ... for nu = 0, 1, ...; ``derivative_<nu>`` beyond."""
    return _DERIVATIVE_NAMES[nu] if nu < len(_DERIVATIVE_NAMES) else f"derivative_{nu}"


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def times_array(name: str, value) -> np.ndarray:
    """Times as a C-contiguous float64 array (any shape): real numbers only (no bool, complex,
    datetime, object or masked arrays); NaN is allowed."""
    if isinstance(value, np.ma.MaskedArray):
        raise ArgumentTypeError(
            f"{name} must be a real number or an array of real numbers, got a masked array "
            f"(fill or compress it first)", name)
    if value is None or isinstance(value, (str, bytes, bool, np.bool_, complex, set, dict)):
        raise ArgumentTypeError(
            f"{name} must be a real number or an array of real numbers, got {_short(value)} of "
            f"type {type(value).__name__}", name)
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as error:
        raise ArgumentTypeError(
            f"{name} must be a real number or an array of real numbers, got {_short(value)}",
            name) from error
    if array.dtype.kind not in "iuf":
        raise ArgumentTypeError(
            f"{name} must be a real number or an array of real numbers, got {_short(value)} "
            f"(dtype {array.dtype})", name)
    return np.asarray(array, dtype=np.float64, order="C")


def _rebuild(model: str, parameters: dict):
    """Unpickle a trajectory: call ``reachplan.<model>(**parameters)``."""
    import reachplan

    return getattr(reachplan, model)(**parameters)


def _frozen(value):
    """A hashable, comparable form of a parameter value (arrays by value)."""
    if isinstance(value, np.ndarray):
        return ("array", value.shape, tuple(value.ravel().tolist()))
    if isinstance(value, (list, tuple)):
        return tuple(_frozen(v) for v in value)
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    return value


def criterion_of(core) -> str:
    """What ``cost()`` evaluates for a planned model, from the compiled trajectory's data."""
    kind, order = core.kind, core.order
    if kind == "fractional":
        return (f"1/2 int_0^T xdot^2 / (s (1 - s))^{order - 1:g} dt, s = t/T "
                f"(the criterion I_s({order:g}, {order:g}) minimises)")
    if kind == "conditions":
        return (f"1/2 int_0^T (d^{order} x / dt^{order})^2 dt + 1/2 sum of the boundary "
                f"penalties w_i (x^(i) - target_i)^2 (eq. 26)")
    if kind == "beta_profile":
        a, b = core.shapes
        return (f"1/2 int_0^T xdot^2 / (s^{a - 1:g} (1 - s)^{b - 1:g}) dt, s = t/T "
                f"(the criterion I_s({a:g}, {b:g}) minimises)")
    if kind == "minimum_time":
        return "T = int_0^T dt (the movement time, s)"
    return f"1/2 int_0^T (d^{order} x / dt^{order})^2 dt"


class Trajectory:
    """An immutable, callable trajectory (made by a model function, not directly).

    Read-only attributes: :attr:`start_time`, :attr:`duration`, :attr:`end_time` (s),
    :attr:`start`, :attr:`end` (positions at the two ends, float for 1-D movements, else
    arrays of shape ``(dims,)``), :attr:`dims`, :attr:`model` (the function that made it),
    :attr:`parameters` (its arguments as given) and :attr:`criterion` (what :meth:`cost`
    evaluates).

    Calling it, ``traj(t, nu=0, *, out=None)``, evaluates the ``nu``-th time derivative at
    ``t`` (s), any shape; NaN gives NaN. ``nu`` is an integer >= 0 (0 position, 1 velocity,
    ...). The result is a float for a scalar ``t`` of a 1-D movement, otherwise an array of
    shape ``t.shape`` (1-D movement) or ``t.shape + (dims,)``; ``out``, a writeable
    C-contiguous float64 array of that shape, receives it instead of a new array (``out`` may
    share memory with ``t``: the times are then copied first).

    Two trajectories are equal when they come from the same model with equal parameters;
    they hash accordingly, and they pickle and copy by re-planning from their parameters.
    """

    __slots__ = ("_core", "_description", "_peak_cache")

    def __init__(self, core, model: str, parameters: dict, criterion: str | None = None):
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_description",
                           (model, tuple(parameters), tuple(parameters.values()), criterion))

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} objects are immutable; cannot set {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"{type(self).__name__} objects are immutable; cannot delete {name!r}")

    @property
    def _model(self) -> str:
        return self._description[0]

    @property
    def _parameters(self) -> dict:
        description = self._description
        return dict(zip(description[1], description[2]))

    def __reduce__(self):
        return (_rebuild, (self._model, dict(self._parameters)))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

    def _key(self):
        return (type(self).__name__, self._model,
                tuple(sorted((k, _frozen(v)) for k, v in self._parameters.items())))

    def __eq__(self, other):
        if not isinstance(other, Trajectory):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    # ------------------------------------------------------------------------- evaluation
    def __call__(self, t, nu=0, *, out=None):
        core = self._core
        if out is None and type(t) is float:
            return core.at(t, nu)
        if isinstance(t, numbers.Real) and not isinstance(t, (bool, np.bool_)) and out is None \
                and not isinstance(t, np.ndarray):
            return core.at(float(t), nu)
        array = times_array("t", t)
        if out is None:
            result = core.evaluate(array, nu)
            if array.ndim == 0 and core.scalar:
                return float(result)
            return result
        if not isinstance(out, np.ndarray) or out.dtype != np.float64 or not out.flags.c_contiguous or not out.flags.writeable:
            raise InvalidArgumentError(
                f"out must be a writeable C-contiguous float64 array, got "
                f"{_short(out) if not isinstance(out, np.ndarray) else f'dtype {out.dtype}'}",
                "out")
        if np.may_share_memory(array, out):
            array = array.copy()
        core.evaluate(array, nu, out)
        return out

    # ------------------------------------------------------------------------- description
    @property
    def start_time(self) -> float:
        """Time of the start, s."""
        return self._core.start_time

    @property
    def duration(self) -> float:
        """Movement time T, s."""
        return self._core.duration

    @property
    def end_time(self) -> float:
        """Time of the end, ``start_time + duration``, s."""
        return self._core.end_time

    @property
    def dims(self) -> int:
        """Number of axes."""
        return self._core.dims

    @property
    def is_scalar(self) -> bool:
        """Whether this is a 1-D movement given by scalar positions (scalar outputs)."""
        return self._core.scalar

    @property
    def model(self) -> str:
        """Name of the model function that made it (``"minimum_effort"``, ...)."""
        return self._model

    @property
    def parameters(self):
        """The arguments of the model function, as given (a read-only mapping)."""
        return MappingProxyType(self._parameters)

    @property
    def criterion(self) -> str:
        """What :meth:`cost` evaluates, in words and symbols."""
        description = self._description
        text = description[3] if len(description) > 3 else None
        return criterion_of(self._core) if text is None else text

    def _position_at(self, time: float):
        value = self._core.at(time, 0)
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
        return value

    @property
    def start(self):
        """Position at ``start_time`` (float for 1-D movements, else a read-only array)."""
        return self._position_at(self.start_time)

    @property
    def end(self):
        """Position at ``end_time`` (float for 1-D movements, else a read-only array)."""
        return self._position_at(self.end_time)

    @property
    def distance(self) -> float:
        """Straight-line distance between :attr:`start` and :attr:`end`."""
        return float(np.linalg.norm(np.atleast_1d(self.end) - np.atleast_1d(self.start)))

    def cost(self) -> float:
        """The value of the criterion the model minimises (see :attr:`criterion`), exactly
        from the closed form or the polynomial coefficients (no quadrature), physical units."""
        return self._core.cost

    # ------------------------------------------------------------------------- peak speed
    def _peak(self) -> tuple[float, float]:
        """(time, speed) of the largest speed: the grid maximum, refined to the root of
        d|v|^2/dt = 2 v . a (scipy's brentq), exact to rounding."""
        try:
            return self._peak_cache
        except AttributeError:
            pass
        from scipy.optimize import brentq

        grid = self.start_time + self.duration * np.linspace(0.0, 1.0, 4097)
        speed = self.speed(grid)
        k = int(np.argmax(speed))
        best_time, best_speed = float(grid[k]), float(speed[k])

        def slope(time: float) -> float:
            point = np.array([time])
            value = float(np.sum(np.atleast_1d(self(point, 1)[0] * self(point, 2)[0])))
            # Next to a singular end (Beta shapes just above 1) the acceleration is infinite:
            # keep the sign, which is all the bracketing needs.
            return value if math.isfinite(value) or math.isnan(value) \
                else math.copysign(np.finfo(float).max, value)

        def inward(i: int) -> float:
            # Just inside the ends (they can be singular for Beta shapes just above 1).
            time = float(grid[i])
            if i == 0:
                return time + max(float(np.spacing(time)), self.duration * 2.0**-64)
            if i == grid.size - 1:
                return float(np.nextafter(time, -np.inf))
            return time

        for i in (0, grid.size - 1):
            inside = inward(i)
            inside_speed = float(self.speed(np.array([inside]))[0])
            if inside_speed > best_speed:
                best_time, best_speed = inside, inside_speed
        for lo, hi in ((k - 1, k), (k, k + 1)):
            if lo < 0 or hi >= grid.size:
                continue
            a, b = inward(lo), inward(hi)
            if slope(a) > 0.0 > slope(b):
                root = brentq(slope, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps)
                root_speed = float(self.speed(np.array([root]))[0])
                if root_speed >= best_speed:
                    best_time, best_speed = float(root), root_speed
                break
        object.__setattr__(self, "_peak_cache", (best_time, best_speed))
        return self._peak_cache

    def speed(self, t) -> np.ndarray:
        """Speed (norm of the velocity), m/s, of shape ``t.shape``."""
        velocity = self(times_array("t", t), 1)
        return np.abs(velocity) if self.is_scalar else np.linalg.norm(velocity, axis=-1)

    @property
    def peak_speed(self) -> float:
        """Largest speed over the movement, m/s."""
        return self._peak()[1]

    @property
    def peak_speed_time(self) -> float:
        """Time of the largest speed, s (absolute, like ``start_time``)."""
        return self._peak()[0]

    @property
    def peak_velocity(self):
        """Velocity at :attr:`peak_speed_time` (float for 1-D movements), m/s."""
        return self(float(self.peak_speed_time), 1)

    # ------------------------------------------------------------------------- sampling
    def sample_times(self, rate: float) -> np.ndarray:
        """Times from ``start_time`` to ``end_time`` at ``rate`` Hz; ``end_time`` is always
        the last sample. At most ``reachplan._core.MAX_SAMPLES`` samples (TooLargeError)."""
        return np.array(_core.sample_times(self.start_time, self.duration, rate))

    def sample(self, rate: float, *, max_derivative: int = 3) -> dict[str, np.ndarray]:
        """Samples at ``rate`` Hz: ``{"time": (N,), "position": ..., "velocity": ..., ...}``
        up to ``max_derivative`` (arrays of shape ``(N,)`` or ``(N, dims)``)."""
        if type(max_derivative) is not int or max_derivative < 0:
            if isinstance(max_derivative, bool) or not isinstance(max_derivative, numbers.Integral):
                raise ArgumentTypeError(
                    f"max_derivative must be an integer, got {max_derivative!r}", "max_derivative")
            if max_derivative < 0:
                raise InvalidArgumentError(
                    f"max_derivative must be an integer >= 0, got {max_derivative!r}",
                    "max_derivative")
        t = self.sample_times(rate)
        table = {"time": t}
        for nu in range(int(max_derivative) + 1):
            table[derivative_name(nu)] = self(t, nu)
        return table

    def to_dataframe(self, rate: float, *, max_derivative: int = 3):
        """Samples at ``rate`` Hz as a pandas DataFrame: column ``time`` (s), then
        ``position``, ``velocity``, ... (1-D) or ``position_x``, ``position_y``, ... ."""
        import pandas as pd

        table = self.sample(rate, max_derivative=max_derivative)
        columns = {"time": table.pop("time")}
        axes = _AXIS_NAMES if self.dims <= 3 else tuple(str(i) for i in range(self.dims))
        for name, values in table.items():
            if self.is_scalar:
                columns[name] = values
            else:
                for d in range(self.dims):
                    columns[f"{name}_{axes[d]}"] = values[:, d]
        return pd.DataFrame(columns)

    def plot(self, **kwargs):
        """Plot position, velocity, acceleration and jerk panels (see
        :func:`reachplan.plotting.plot_trajectories`). Returns the matplotlib figure."""
        from .plotting import plot_trajectories

        return plot_trajectories([self], **kwargs)

    def __repr__(self) -> str:
        shown = ", ".join(f"{k}={v!r}" for k, v in self._parameters.items())
        return f"<{type(self).__name__} {self._model}({shown})>"


def planned(cls, core, model: str, names: tuple, values: tuple):
    """The trajectory of a model function: ``cls`` over ``core``, with the model's name and
    its arguments (``names`` and ``values``); the criterion text follows from ``core``. (Model
    functions inline these three calls: planning one movement is a hot path.)"""
    self = _new(cls)
    _set_core(self, core)
    _set_description(self, (model, names, values))
    return self


_new = object.__new__
_set_core = Trajectory._core.__set__
_set_description = Trajectory._description.__set__
