"""Covariance of fitted parameters from the Jacobian at the solution.

Residuals of filtered, differentiated data are correlated, so the textbook
``s^2 (J^T J)^-1`` is too small. Three methods (``covariance=``):

- ``"noise"`` (default): the sandwich ``s^2 (J^T J)^-1 J^T R J (J^T J)^-1`` with ``R`` the exact
  correlation of white position noise after the preprocessing (``J^T R J = G^T G / scale`` with
  ``G = M^T J``, :class:`~reachplan.fitting.model_filter.ModelFilter`);
- ``"hac"``: Newey-West, Bartlett weights over ``lags`` lags (robust to model misfit);
- ``"classic"``: ``s^2 (J^T J)^-1``.

``s^2 = RSS / (n - k)``. A Jacobian that is singular once its columns are scaled to unit norm
(a parameter the data do not determine) gives NaN and a diagnostic.
"""

from __future__ import annotations

import functools
import math
from typing import List, Optional, Sequence

import numpy as np

__all__ = ["COVARIANCE_METHODS", "hac_lags", "parameter_covariance", "inverse_normal_matrix"]

COVARIANCE_METHODS = ("noise", "hac", "classic")


def hac_lags(rate: float, cutoff: Optional[float], samples: int) -> int:
    """Bartlett lags of the Newey-West estimator: one correlation length of the filter
    (``rate / cutoff`` samples), or the usual ``4 (n / 100)^(2/9)`` without a filter."""
    if cutoff:
        return int(math.ceil(rate / cutoff))
    return int(math.ceil(4 * (samples / 100) ** (2 / 9)))


def inverse_normal_matrix(jacobian: np.ndarray, names: Sequence[str],
                          notes: List[str]) -> Optional[np.ndarray]:
    """``(J^T J)^-1`` of a Jacobian (n, k), or None (with a note) where J is singular after
    scaling its columns to unit norm (the test is about identifiability, not units)."""
    k = jacobian.shape[1]
    normal = jacobian.T @ jacobian
    norms = np.sqrt(normal.diagonal())
    with np.errstate(all="ignore"):
        scaled = normal / (norms[:, None] * norms[None, :])
        eigen = np.linalg.eigvalsh(scaled) if np.isfinite(scaled).all() else np.full(k, np.nan)
    if not np.isfinite(eigen).all() or not (norms > 0).all() or eigen[0] <= 1e-13 * eigen[-1]:
        notes.append(
            "the Jacobian is singular at the solution: no error bars (some of "
            f"{', '.join(names)} are not determined by the data; fix one or narrow the window)")
        return None
    try:
        return np.linalg.inv(normal)
    except np.linalg.LinAlgError:
        notes.append("the Jacobian is singular at the solution: no error bars")
        return None


def noise_meat(jacobian: np.ndarray, operator, positions_only: bool = False) -> np.ndarray:
    """``J^T R J`` with ``R`` the correlation of white position noise after the preprocessing
    ``operator`` (None: no preprocessing, ``R = I``)."""
    if operator is None:
        return jacobian.T @ jacobian
    g = operator.noise_adjoint(jacobian, positions_only)
    return (g.T @ g) / operator.noise_scale(positions_only)


def parameter_covariance(jacobian: np.ndarray, residuals: np.ndarray, method: str, lags: int,
                         operator, names: Sequence[str], notes: List[str],
                         positions_only: bool = False) -> np.ndarray:
    """Covariance (k, k) of the parameters of a least-squares fit with Jacobian (n, k) and
    residuals (n,) by ``method`` (see the module docstring); NaN where J is singular."""
    n, k = jacobian.shape
    if k == 0:
        return np.zeros((0, 0))
    inverse = inverse_normal_matrix(jacobian, names, notes)
    if inverse is None:
        return np.full((k, k), np.nan)
    dof = max(n - k, 1)
    if method == "classic":
        return inverse * float(residuals @ residuals) / dof
    if method == "noise":
        variance = float(residuals @ residuals) / dof
        return inverse @ noise_meat(jacobian, operator, positions_only) @ inverse * variance
    # Newey-West: sum over lags l of w_l (G[l:]^T G[:-l] + transpose) = G^T W G, W Toeplitz
    g = jacobian * residuals[:, None]
    bartlett = 1.0 - np.arange(lags + 1) / (lags + 1.0)
    return inverse @ toeplitz_quadratic(g, bartlett) @ inverse * (n / dof)


def toeplitz_quadratic(matrix: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``matrix.T @ W @ matrix`` for the symmetric Toeplitz W with first row ``weights``
    (zero beyond), by FFT: the circular correlation equals the linear one once the length
    covers n + len(weights)."""
    n = matrix.shape[0]
    if weights.size == 1:
        return weights[0] * (matrix.T @ matrix)
    size = 1 << int(math.ceil(math.log2(n + weights.size)))
    spectrum = _toeplitz_spectrum(size, weights.tobytes())
    transform = np.fft.rfft(np.ascontiguousarray(matrix.T), n=size)
    return ((transform.conj() * spectrum) @ transform.T).real / size


@functools.lru_cache(maxsize=64)
def _toeplitz_spectrum(size: int, weights_bytes: bytes) -> np.ndarray:
    weights = np.frombuffer(weights_bytes)
    kernel = np.zeros(size)
    kernel[:weights.size] = weights
    kernel[size - weights.size + 1:] = weights[:0:-1]
    spectrum = np.fft.rfft(kernel).real
    multiplicity = np.full(spectrum.size, 2.0)
    multiplicity[0] = 1.0
    if size % 2 == 0:
        multiplicity[-1] = 1.0
    return spectrum * multiplicity
