"""The start and end positions of the fitted movement, by linear least squares.

With the fitted profile ``p(s)``, ``x(t) = start + (end - start) p(s)`` is linear in ``start``
and ``end``: one solve of the 2x2 normal equations for all axes at once (fixed positions are
moved to the left-hand side). Standard errors by the same covariance method as the speed
parameters, with the noise correlation of positions (the filter only).
"""

from __future__ import annotations

import dataclasses
from typing import Mapping

import numpy as np

from .covariance import parameter_covariance
from .models import SpeedModel
from .parameters import POSITION_NAMES, position_vector
from .window import FitWindow

__all__ = ["PositionFit", "fit_positions"]


@dataclasses.dataclass(frozen=True, eq=False)
class PositionFit:
    """``start`` and ``end`` (dims,), their standard errors ``start_stderr``, ``end_stderr``
    (dims,; 0 where fixed) and the fitted positions (n, dims) over the window."""

    start: np.ndarray
    end: np.ndarray
    start_stderr: np.ndarray
    end_stderr: np.ndarray
    fitted: np.ndarray


def fit_positions(model: SpeedModel, window: FitWindow, values: Mapping[str, float],
                  fixed: Mapping, covariance: str, lags: int, operator) -> PositionFit:
    """Fit ``start`` and ``end`` to the window's positions for the fitted speed-model
    ``values`` (see the module docstring)."""
    time, positions, dims = window.time, window.positions, window.dims
    shape = {n: values[n] for n in model.shape_names}
    p = model.profile((time - values["start_time"]) / values["duration"], shape)
    design = np.empty((p.size, 2))
    design[:, 0] = 1.0 - p
    design[:, 1] = p
    coef = np.empty((2, dims))
    errors = np.zeros((2, dims))
    target = positions.copy()
    regress = []
    for i, name in enumerate(POSITION_NAMES):
        if name in fixed:
            coef[i] = position_vector(name, fixed[name], dims)
            target -= design[:, [i]] * coef[i][None, :]
        else:
            regress.append(i)
    if regress:
        sub = design[:, regress]
        normal = sub.T @ sub
        try:  # at most 2 unknowns per axis: the normal equations are fine and fast
            solved = np.linalg.solve(normal, sub.T @ target)
        except np.linalg.LinAlgError:
            solved, *_ = np.linalg.lstsq(sub, target, rcond=None)
        coef[regress] = solved
        residual = target - sub @ solved
        if covariance == "noise" and operator is not None:
            # the same design and noise correlation on every axis: one sandwich, scaled per
            # axis by that axis's residual variance
            try:
                inverse = np.linalg.inv(normal)
            except np.linalg.LinAlgError:
                inverse = np.full(normal.shape, np.nan)
            g = operator.noise_adjoint(sub, True)
            c = inverse @ (g.T @ g) @ inverse / operator.noise_scale(True)
            variance = (residual * residual).sum(axis=0) / max(sub.shape[0] - sub.shape[1], 1)
            errors[regress] = np.sqrt(np.maximum(c.diagonal(), 0))[:, None] * \
                np.sqrt(variance)[None, :]
        else:
            for d in range(dims):
                c = parameter_covariance(sub, residual[:, d], covariance, lags, operator, (), [],
                                         positions_only=True)
                errors[regress, d] = np.sqrt(np.maximum(c.diagonal(), 0))
    return PositionFit(start=coef[0], end=coef[1], start_stderr=errors[0], end_stderr=errors[1],
                       fitted=design @ coef)
