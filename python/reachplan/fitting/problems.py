"""The least-squares problems of the speed fit, one per kind of model.

A problem has ``residual(x)`` (n,), ``jacobian(x)`` (n, k) and ``evaluate(x) -> (speed,
jacobian)`` over the k varied parameters ``x``; evaluating the same ``x`` twice in a row
costs nothing (the optimizer asks for the residual and the Jacobian at one point in two calls).
A point outside the model's domain (``duration <= 0``, a shape parameter outside its domain)
raises :class:`~reachplan.exceptions.InvalidArgumentError` naming the parameter.

- Beta family (minimum jerk, minimum effort, Beta profile): the whole problem lives in the Rust
  core (``_core.BetaSpeedProblem``: kernel, preprocessing operator, usable samples, Jacobian
  columns of the varied parameters).
- Other models (weighted, minimum time): :class:`PythonSpeedProblem` over the adapter's
  :meth:`~reachplan.fitting.models.SpeedModel.speed`.
"""

from __future__ import annotations

from typing import Dict, Sequence

import numpy as np

from .. import _core
from ..exceptions import InvalidArgumentError
from .models import SpeedModel, parameter_names
from .parameters import domain_of
from .window import FitWindow

__all__ = ["beta_speed_problem", "PythonSpeedProblem"]


def _internal_names(model_names: Sequence[str], use_end: bool):
    return tuple("end_time" if (n == "duration" and use_end) else n for n in model_names)


def beta_speed_problem(model: SpeedModel, window: FitWindow, operator,
                       values: Dict[str, float], free: Sequence[str], use_end: bool):
    """The core's problem of a Beta-family ``model`` (see the module docstring); ``values``
    holds every parameter (``end_time`` instead of ``duration`` when ``use_end``), ``free`` the
    names of the varied ones in the order of ``x``."""
    names = _internal_names(parameter_names(model), use_end)
    return _core.BetaSpeedProblem(
        model.name, np.ascontiguousarray(window.grid, dtype=np.float64),
        np.ascontiguousarray(window.speed, dtype=np.float64),
        None if window.all_usable else np.ascontiguousarray(window.usable),
        None if operator is None else operator.sos,
        False if operator is None else bool(operator.central),
        0 if operator is None else int(operator.pad),
        [float(values[n]) for n in names], [names.index(n) for n in free], bool(use_end))


class PythonSpeedProblem:
    """The speed fit of a model evaluated by its adapter (see the module docstring)."""

    def __init__(self, model: SpeedModel, window: FitWindow, operator, values: Dict[str, float],
                 free: Sequence[str], use_end: bool):
        self.model, self.window, self.operator = model, window, operator
        self.values, self.free, self.use_end = dict(values), tuple(free), use_end
        continuous = tuple(n for n in parameter_names(model) if n not in model.discrete)
        internal = _internal_names(continuous, use_end)
        # (model Jacobian columns) @ transform = Jacobian of the varied internal parameters
        transform = np.eye(len(continuous))
        if use_end:
            # d/d start_time at fixed end_time = d/d start_time - d/d duration
            transform[continuous.index("duration"), continuous.index("start_time")] = -1.0
        self.transform = transform[:, [internal.index(n) for n in self.free]]
        self._key = None

    def _check_domain(self, values: Dict[str, float]) -> None:
        for name in ("duration",) + self.model.shape_names:
            low, high, open_low = domain_of(self.model, name)
            value = values[name]
            if not (value > low if open_low else value >= low) or not value <= high:
                raise InvalidArgumentError(
                    f"{name} must lie in the model's domain, got {value!r}", name)

    def evaluate(self, x: np.ndarray):
        """(model speed (n,), Jacobian (n, k)) at the varied parameters ``x`` (k,)."""
        key = np.asarray(x, dtype=float).tobytes()
        if key != self._key:
            self._key = None
            values = self.values
            for name, v in zip(self.free, np.asarray(x, dtype=float).tolist()):
                values[name] = v
            if self.use_end:
                values["duration"] = values["end_time"] - values["start_time"]
            self._check_domain(values)
            shape = {n: values[n] for n in self.model.shape_names}
            speed, jacobian = self.model.speed(self.window.grid, values["start_time"],
                                               values["duration"], values["amplitude"], shape,
                                               self.operator)
            if not self.window.all_usable:
                speed, jacobian = speed[self.window.usable], jacobian[self.window.usable]
            self._speed, self._jacobian = speed, jacobian @ self.transform
            self._residual = speed - self.window.speed
            self._key = key
        return self._speed, self._jacobian

    def residual(self, x: np.ndarray) -> np.ndarray:
        """Model speed minus observed speed (n,)."""
        self.evaluate(x)
        return self._residual

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """Jacobian of the residual in the varied parameters (n, k)."""
        return self.evaluate(x)[1]
