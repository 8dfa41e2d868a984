"""Model adapters of the fit: one small class per model.

Every model is fitted through its speed profile along the movement::

    v(t) = (L / T) p'(s),   s = (t - start_time) / T,   0 < s < 1,   v = 0 outside,

with ``p`` the model's normalised position profile (``p(0) = 0``, ``p(1) = 1``), ``T`` the
``duration`` and ``L`` the ``amplitude`` (path length, m). An adapter knows its shape
parameters (named as in the planning functions), their default bounds, a starting value from
the data, the speed model with its analytic Jacobian over a whole sample array, the
least-squares problem the optimizer solves (:meth:`SpeedModel.speed_problem`), the position
profile ``p(s)`` and how to build the fitted :class:`reachplan.Trajectory`.

Jacobian columns are always ``(start_time, duration, amplitude, *shape_names)``. Model names
are those of the planning functions: ``minimum_jerk``, ``minimum_effort``, ``beta_profile``,
``weighted`` (boundary conditions of ``reachplan.weighted``) and ``minimum_time``.
"""

from __future__ import annotations

import functools
import math
from typing import Dict, Tuple

import numpy as np

from .. import _core
from ..exceptions import ArgumentTypeError, InvalidArgumentError

__all__ = ["MODELS", "get_model", "SpeedModel"]

_TIMING = ("start_time", "duration", "amplitude")


class SpeedModel:
    """Base class: a model of the speed profile (see the module docstring)."""

    name: str = ""
    shape_names: Tuple[str, ...] = ()
    #: default bounds of the shape parameters (the fit's box unless ``bounds=`` says otherwise)
    shape_bounds: Dict[str, Tuple[float, float]] = {}
    #: integer shape parameters chosen by trying every value (not by least squares)
    discrete: Tuple[str, ...] = ()

    def available(self) -> None:
        """Raise InvalidArgumentError if the planning function is missing from this build."""

    def shape_domain(self) -> Dict[str, Tuple[float, float]]:
        """The closed interval of values each shape parameter may take (the planning
        function's domain); fixed values, bounds and starting values must lie inside it."""
        return {}

    def shape_guess(self, peak_fraction: float) -> Dict[str, float]:
        """Starting values of the shape parameters from the observed time of peak speed as a
        fraction of the segment duration."""
        return {}

    def peak(self, shape: Dict[str, float]) -> Tuple[float, float]:
        """(time of peak as a fraction of T, Vmax T / L) of the normalised profile."""
        s = np.linspace(0.0, 1.0, 2001)[1:-1]
        v = self.normalized_speed(s, shape)
        k = int(np.argmax(v))
        return float(s[k]), float(v[k])

    def normalized_speed(self, s: np.ndarray, shape: Dict[str, float]) -> np.ndarray:
        value, _ = self.speed(np.asarray(s, dtype=float), 0.0, 1.0, 1.0, shape)
        return value

    def speed(self, t: np.ndarray, start_time: float, duration: float, amplitude: float,
              shape: Dict[str, float], operator=None) -> Tuple[np.ndarray, np.ndarray]:
        """Speed (N,) at times ``t`` (N,) and its Jacobian (N, 3 + number of continuous shape
        parameters), passed through the preprocessing ``operator`` (a
        :class:`~reachplan.fitting.model_filter.ModelFilter`) if given (uniform ``t``)."""
        value, jacobian = self.raw_speed(t, start_time, duration, amplitude, shape)
        if operator is None:
            return value, jacobian
        out = _core.apply_speed_operator(np.column_stack([value, jacobian]), operator.sos,
                                         operator.central, operator.pad)
        return out[:, 0], out[:, 1:]

    def raw_speed(self, t, start_time, duration, amplitude, shape):
        """The model speed and Jacobian without preprocessing."""
        raise NotImplementedError

    def speed_problem(self, window, operator, values, free, use_end):
        """The least-squares problem of the speed fit on ``window`` (a
        :class:`~reachplan.fitting.window.FitWindow`): an object with ``residual(x)``,
        ``jacobian(x)`` and ``evaluate(x) -> (speed, jacobian)`` over the varied parameters
        ``free`` (names, in the order of ``x``); ``values`` holds every parameter (``end_time``
        instead of ``duration`` when ``use_end``)."""
        from .problems import PythonSpeedProblem

        return PythonSpeedProblem(self, window, operator, values, free, use_end)

    def profile(self, s: np.ndarray, shape: Dict[str, float]) -> np.ndarray:
        """Normalised position profile p(s), s in [0, 1] (clamped outside)."""
        unit = self.trajectory(0.0, 1.0, 1.0, 0.0, shape)
        return np.asarray(unit(np.clip(np.asarray(s, dtype=float), 0.0, 1.0)), dtype=float)

    def trajectory(self, start, end, duration: float, start_time: float,
                   shape: Dict[str, float]):
        """The fitted movement as a normal reachplan Trajectory."""
        raise NotImplementedError


def _from_normalized(t, start_time, duration, amplitude, velocity, acceleration, shape_columns):
    """Assemble speed and Jacobian from the normalised p'(s), p''(s) and d p'/d shape."""
    scale = amplitude / duration
    scale2 = amplitude / (duration * duration)
    s = (t - start_time) / duration
    inside = (s > 0.0) & (s < 1.0)
    value = np.where(inside, scale * velocity, 0.0)
    columns = [np.where(inside, -scale2 * acceleration, 0.0),
               np.where(inside, -scale2 * (velocity + s * acceleration), 0.0),
               np.where(inside, velocity / duration, 0.0)]
    columns += [np.where(inside, scale * c, 0.0) for c in shape_columns]
    return value, np.stack(columns, axis=1)


class _BetaFamily(SpeedModel):
    """Models whose speed is a Beta density: the speed, its Jacobian and the whole
    least-squares problem are evaluated in the Rust core (``_core.BetaSpeedProblem``, which
    knows the family by the model name)."""

    def _beta(self, t, start_time, duration, amplitude, a, b, operator):
        t = np.ascontiguousarray(t, dtype=np.float64)
        if operator is None:
            return _core.beta_speed_profile(t, float(start_time), float(duration),
                                            float(amplitude), float(a), float(b))
        return _core.beta_speed_profile(t, float(start_time), float(duration), float(amplitude),
                                        float(a), float(b), operator.sos, operator.central,
                                        operator.pad)

    def speed_problem(self, window, operator, values, free, use_end):
        from .problems import beta_speed_problem

        return beta_speed_problem(self, window, operator, values, free, use_end)


class MinimumJerk(_BetaFamily):
    """``reachplan.minimum_jerk`` rest to rest: p = I_s(3, 3), no shape parameter."""

    name = "minimum_jerk"

    def peak(self, shape):
        return 0.5, 1.875

    def speed(self, t, start_time, duration, amplitude, shape, operator=None):
        value, jac = self._beta(t, start_time, duration, amplitude, 3.0, 3.0, operator)
        return value, jac[:, :3]

    def profile(self, s, shape):
        s = np.clip(s, 0.0, 1.0)
        return s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)

    def trajectory(self, start, end, duration, start_time, shape):
        from ..minimum_effort import minimum_jerk

        return minimum_jerk(start, end, duration, start_time=start_time)


class MinimumEffort(_BetaFamily):
    """``reachplan.minimum_effort`` rest to rest with a fitted real ``order`` n:
    p = I_s(n, n)."""

    name = "minimum_effort"
    shape_names = ("order",)
    shape_bounds = {"order": (1.0, 20.0)}

    def shape_domain(self):
        from ..minimum_effort import MAX_ORDER

        return {"order": (1.0, float(MAX_ORDER))}

    def shape_guess(self, peak_fraction):
        return {"order": 3.0}

    def peak(self, shape):
        n = shape["order"]
        return 0.5, math.exp((n - 1) * math.log(0.25) - _ln_beta(n, n))

    def speed(self, t, start_time, duration, amplitude, shape, operator=None):
        n = shape["order"]
        value, jac = self._beta(t, start_time, duration, amplitude, n, n, operator)
        return value, np.column_stack([jac[:, :3], jac[:, 3] + jac[:, 4]])

    def profile(self, s, shape):
        n = float(shape["order"])
        return _core.beta_position_profile(np.ascontiguousarray(s, dtype=np.float64), n, n)

    def trajectory(self, start, end, duration, start_time, shape):
        from ..minimum_effort import minimum_effort

        return minimum_effort(start, end, duration, order=float(shape["order"]),
                              start_time=start_time)


class BetaProfile(_BetaFamily):
    """``reachplan.beta_profile``, the asymmetric profile I_s(a, b) of eq. 17."""

    name = "beta_profile"
    shape_names = ("a", "b")
    shape_bounds = {"a": (1.0, 50.0), "b": (1.0, 50.0)}

    def shape_domain(self):
        return {"a": (1.0, math.inf), "b": (1.0, math.inf)}

    def shape_guess(self, peak_fraction):
        # mode (a - 1) / (a + b - 2) = peak fraction, with a + b = 6 as for minimum jerk
        phi = min(max(peak_fraction, 0.15), 0.85)
        return {"a": 1.0 + 4.0 * phi, "b": 1.0 + 4.0 * (1.0 - phi)}

    def peak(self, shape):
        a, b = shape["a"], shape["b"]
        if a + b <= 2.0:
            return super().peak(shape)
        mode = (a - 1.0) / (a + b - 2.0)
        if mode <= 0.0 or mode >= 1.0:
            return super().peak(shape)
        return mode, math.exp((a - 1) * math.log(mode) + (b - 1) * math.log1p(-mode)
                              - _ln_beta(a, b))

    def speed(self, t, start_time, duration, amplitude, shape, operator=None):
        return self._beta(t, start_time, duration, amplitude, shape["a"], shape["b"], operator)

    def profile(self, s, shape):
        return _core.beta_position_profile(np.ascontiguousarray(s, dtype=np.float64),
                                           float(shape["a"]), float(shape["b"]))

    def trajectory(self, start, end, duration, start_time, shape):
        from ..minimum_effort import beta_profile

        return beta_profile(start, end, duration, a=float(shape["a"]), b=float(shape["b"]),
                            start_time=start_time)


def _ln_beta(a: float, b: float) -> float:
    return math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b)


class Weighted(SpeedModel):
    """Minimum jerk (order 3) rest to rest with weighted (soft) zero accelerations at both
    ends, normalised weight ``wbar = w T`` (paper eq. 30)::

        x = L (A(s) + wbar B(s)) / (12 + wbar),
        A = 30 s^2 - 30 s^4 + 12 s^5,   B = 10 s^3 - 15 s^4 + 6 s^5 (minimum jerk)

    wbar = 0 leaves the accelerations free (natural), wbar -> infinity gives minimum jerk.
    """

    name = "weighted"
    shape_names = ("normalized_weight",)
    shape_bounds = {"normalized_weight": (0.0, 1000.0)}

    def available(self):
        import reachplan

        if not hasattr(reachplan, "weighted"):
            raise InvalidArgumentError(
                "model 'weighted' needs reachplan.weighted (weighted boundary conditions), "
                "which this build of reachplan does not have", "model")

    def shape_domain(self):
        return {"normalized_weight": (0.0, math.inf)}

    def shape_guess(self, peak_fraction):
        return {"normalized_weight": 12.0}

    @staticmethod
    def normalized(s, w):
        """p, p', p'' and dp'/dwbar of eq. 30 at s (arrays)."""
        s2, s3 = s * s, s * s * s
        a0 = 30 * s2 - 30 * s2 * s2 + 12 * s2 * s3
        a1 = 60 * s - 120 * s3 + 60 * s2 * s2
        a2 = 60 - 360 * s2 + 240 * s3
        b0 = 10 * s3 - 15 * s2 * s2 + 6 * s2 * s3
        b1 = 30 * s2 - 60 * s3 + 30 * s2 * s2
        b2 = 60 * s - 180 * s2 + 120 * s3
        d = 12.0 + w
        return (a0 + w * b0) / d, (a1 + w * b1) / d, (a2 + w * b2) / d, (12.0 * b1 - a1) / (d * d)

    def raw_speed(self, t, start_time, duration, amplitude, shape):
        t = np.asarray(t, dtype=float)
        s = (t - start_time) / duration
        _, p1, p2, dw = self.normalized(s, float(shape["normalized_weight"]))
        return _from_normalized(t, start_time, duration, amplitude, p1, p2, [dw])

    def profile(self, s, shape):
        s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
        return self.normalized(s, float(shape["normalized_weight"]))[0]

    def trajectory(self, start, end, duration, start_time, shape):
        import reachplan

        self.available()
        w = float(shape["normalized_weight"])
        boundary = [0.0, reachplan.weighted(0.0, normalized_weight=w)]
        return reachplan.minimum_effort(start, end, duration, order=3, initial=boundary,
                                        final=list(boundary), start_time=start_time)


@functools.lru_cache(maxsize=64)
def _unit_minimum_time(order: int):
    import reachplan

    return reachplan.minimum_time(0.0, 1.0, order=order, duration=1.0)


class MinimumTime(SpeedModel):
    """``reachplan.minimum_time`` (bang-bang control of the order-n integrator, Sec. III),
    rest to rest, scaled to the fitted duration. The integer ``order`` is chosen by the fit:
    every order in its bounds (default 2..8) is fitted and the best (least squares) kept."""

    name = "minimum_time"
    shape_names = ("order",)
    shape_bounds = {"order": (2, 8)}
    discrete = ("order",)

    def available(self):
        import reachplan

        if not hasattr(reachplan, "minimum_time"):
            raise InvalidArgumentError(
                "model 'minimum_time' needs reachplan.minimum_time, which this build of "
                "reachplan does not have", "model")

    def shape_domain(self):
        from ..minimum_time import MAX_ORDER

        return {"order": (1.0, float(MAX_ORDER))}

    def shape_guess(self, peak_fraction):
        return {"order": 3}

    def raw_speed(self, t, start_time, duration, amplitude, shape):
        t = np.asarray(t, dtype=float)
        unit = _unit_minimum_time(int(shape["order"]))
        s = np.clip((t - start_time) / duration, 0.0, 1.0)
        p1 = np.asarray(unit(s, 1), dtype=float)
        p2 = np.asarray(unit(s, 2), dtype=float)
        return _from_normalized(t, start_time, duration, amplitude, p1, p2, [])

    def profile(self, s, shape):
        unit = _unit_minimum_time(int(shape["order"]))
        return np.asarray(unit(np.clip(np.asarray(s, dtype=float), 0.0, 1.0)), dtype=float)

    def trajectory(self, start, end, duration, start_time, shape):
        import reachplan

        self.available()
        return reachplan.minimum_time(start, end, order=int(shape["order"]), duration=duration,
                                      start_time=start_time)


MODELS: Dict[str, SpeedModel] = {m.name: m for m in
                                 (MinimumJerk(), MinimumEffort(), BetaProfile(), Weighted(),
                                  MinimumTime())}
"""Model name (``model=``) -> adapter."""


def get_model(model) -> SpeedModel:
    """The adapter of a model name (``"minimum_jerk"``, ``"minimum_effort"``,
    ``"beta_profile"``, ``"weighted"``, ``"minimum_time"``)."""
    if not isinstance(model, str):
        raise ArgumentTypeError(
            f"model must be a model name ({', '.join(repr(m) for m in MODELS)}), got "
            f"{model!r} of type {type(model).__name__}", "model")
    adapter = MODELS.get(model)
    if adapter is None:
        raise InvalidArgumentError(
            f"model must be one of {', '.join(repr(m) for m in MODELS)}, got {model!r}", "model")
    adapter.available()
    return adapter


def parameter_names(model: SpeedModel) -> Tuple[str, ...]:
    """Names of the speed-fit parameters, in Jacobian column order."""
    return _TIMING + model.shape_names
