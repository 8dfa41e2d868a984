"""The trajectory object every model returns.

A :class:`Trajectory` is an immutable function of time. ``traj(t, nu=0)`` evaluates the
``nu``-th time derivative at a scalar or an array ``t`` (seconds), like scipy's curves.

Units: positions in the unit of ``start``/``end`` (call it m), times in s, the ``nu``-th
derivative in m/s**nu.

Outside ``[start_time, end_time]`` the trajectory holds its boundary state: the position stays
at its value at the nearest end and every derivative (``nu >= 1``) is zero. For a movement that
does not end at rest this makes the derivatives jump at the ends. A NaN time gives NaN.
"""

from __future__ import annotations

import math
import numpy as np

from . import _core, _validation
from .exceptions import InvalidArgumentError

__all__ = ["Trajectory"]

_AXIS_NAMES = ("x", "y", "z")
_DERIVATIVE_NAMES = ("position", "velocity", "acceleration", "jerk", "snap", "crackle", "pop")


def _rebuild(model: str, parameters: dict) -> "Trajectory":
    """Unpickle a Trajectory: call ``reachplan.<model>(**parameters)``."""
    import reachplan

    return getattr(reachplan, model)(**parameters)


def derivative_name(nu: int) -> str:
    """``position``, ``velocity``, ... for nu = 0, 1, ...; ``derivative_<nu>`` beyond."""
    return _DERIVATIVE_NAMES[nu] if nu < len(_DERIVATIVE_NAMES) else f"derivative_{nu}"


def _evaluate(trajectory: "Trajectory", t, nu, out):
    """The general (validating) path of ``Trajectory.__call__``; the compiled base class
    handles a float ``t`` with an int ``nu`` itself and hands everything else to this."""
    if type(nu) is not int or nu < 0:
        nu = _validation.integer("nu", nu, minimum=0)
    scalar = trajectory._scalar
    if out is None and type(t) is float:
        if scalar:
            return trajectory.evaluate_scalar(t, nu)
        return trajectory.evaluate_point(t, nu)
    array = _validation.times("t", t)
    if out is None:
        result = trajectory.evaluate(array, nu, not scalar)
        if array.ndim == 0 and scalar:
            return float(result)
        return result
    expected = array.shape if scalar else array.shape + (trajectory.dims,)
    if not isinstance(out, np.ndarray) or out.dtype != np.float64 or out.shape != expected \
            or not out.flags.c_contiguous or not out.flags.writeable:
        raise InvalidArgumentError(
            f"out must be a writeable C-contiguous float64 array of shape {expected}, got "
            f"{type(out).__name__} {getattr(out, 'shape', '')} {getattr(out, 'dtype', '')}",
            "out",
        )
    trajectory.evaluate_into(array, nu, out)
    return out


class Trajectory(_core.CoreTrajectory):
    """An immutable, callable trajectory (build it with a model function, not directly).

    ``Trajectory(core, *, scalar, model, parameters, criterion)`` wraps a compiled trajectory
    ``core`` (from ``reachplan._core``) with its description; model functions do this.

    Parameters are read-only attributes: :attr:`start_time`, :attr:`duration`,
    :attr:`end_time` (s), :attr:`start`, :attr:`end` (positions at the two ends, float for 1-D
    movements, else arrays of shape ``(dims,)``), :attr:`dims`, :attr:`model` (the function that
    made it), :attr:`parameters` (its arguments) and :attr:`criterion` (what :meth:`cost`
    evaluates).

    Calling it, ``traj(t, nu=0, *, out=None)``, evaluates the ``nu``-th time derivative at
    ``t`` (s), any shape; NaN gives NaN. ``nu`` is any integer >= 0 (0 position, 1 velocity,
    ...). The result is a float for a scalar ``t`` of a 1-D movement, otherwise an array of
    shape ``t.shape`` (1-D movement) or ``t.shape + (dims,)``; ``out``, a writeable
    C-contiguous float64 array of that shape, receives it instead of a new array. The data
    and the evaluation kernels live in the compiled base class (``reachplan._core``).
    """

    __slots__ = ()

    def __setattr__(self, name, value):
        raise AttributeError(f"Trajectory objects are immutable; cannot set {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"Trajectory objects are immutable; cannot delete {name!r}")

    def __reduce__(self):
        # Pickle by rebuilding from the model function and its arguments (parallel fitting).
        return (_rebuild, (self.model, dict(self.parameters)))

    # start_time, duration, end_time, dims, model, parameters and criterion are read-only
    # properties of the compiled base class (documented in the class docstring).

    @property
    def is_scalar(self) -> bool:
        """Whether this is a 1-D movement given by scalar positions (scalar outputs)."""
        return self._scalar

    def _position_at(self, time: float):
        value = self.evaluate_point(float(time), 0)
        value.setflags(write=False)
        return float(value[0]) if self._scalar else value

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
        from the closed form or the polynomial coefficients (no quadrature), physical units.
        """
        return self._cost

    # ----------------------------------------------------------------------------- peak speed
    def _peak(self) -> tuple[float, float]:
        """(time, speed) of the largest speed: the grid maximum, refined to the root of
        d|v|^2/dt = 2 v . a (scipy's brentq), which is exact to rounding (a maximum located
        from speed values alone is only good to sqrt(eps))."""
        if "peak" not in self._cache:
            from scipy.optimize import brentq

            grid = self.start_time + self.duration * np.linspace(0.0, 1.0, 4097)
            speed = self.speed(grid)
            k = int(np.argmax(speed))
            best_time, best_speed = float(grid[k]), float(speed[k])

            def slope(time: float) -> float:
                point = np.array([time])
                value = float(np.sum(np.atleast_1d(self(point, 1)[0] * self(point, 2)[0])))
                # The acceleration is infinite next to a singular end (Beta shapes just above
                # 1): keep the sign, which is all the bracketing needs.
                return value if math.isfinite(value) or math.isnan(value) \
                    else math.copysign(np.finfo(float).max, value)

            def inward(i: int) -> float:
                # The ends themselves can be singular (a Beta shape just above 1 has speed 0
                # exactly at the end but its supremum right next to it): use points just
                # inside (s = 2^-64 at the start, one ulp before end_time at the end).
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
            self._cache["peak"] = (best_time, best_speed)
        return self._cache["peak"]

    def speed(self, t) -> np.ndarray:
        """Speed (norm of the velocity), m/s, of shape ``t.shape``."""
        velocity = self(np.asarray(t, dtype=float), 1)
        return np.abs(velocity) if self._scalar else np.linalg.norm(velocity, axis=-1)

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

    # ----------------------------------------------------------------------------- sampling
    def sample_times(self, rate: float) -> np.ndarray:
        """Times from ``start_time`` to ``end_time`` at ``rate`` Hz; ``end_time`` is always
        the last sample."""
        rate = _validation.positive("rate", rate)
        count = int(math.floor(self.duration * rate + 1e-9)) + 1
        t = self.start_time + np.arange(count) / rate
        if self.end_time - t[-1] > 1e-9 / rate:
            t = np.append(t, self.end_time)
        else:
            t[-1] = self.end_time
        return t

    def sample(self, rate: float, *, max_derivative: int = 3) -> dict[str, np.ndarray]:
        """Samples at ``rate`` Hz: ``{"time": (N,), "position": ..., "velocity": ..., ...}``
        up to ``max_derivative`` (arrays of shape ``(N,)`` or ``(N, dims)``)."""
        max_derivative = _validation.integer("max_derivative", max_derivative, minimum=0)
        t = self.sample_times(rate)
        table = {"time": t}
        for nu in range(max_derivative + 1):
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
            if self._scalar:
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
        shown = ", ".join(f"{k}={v!r}" for k, v in self.parameters.items())
        return f"<Trajectory {self.model}({shown})>"


_core._set_trajectory_class(Trajectory)
