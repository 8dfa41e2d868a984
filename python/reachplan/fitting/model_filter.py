"""The preprocessing of the data, applied to the model: the zero-phase Butterworth low-pass and
the central difference of :func:`reachplan.preprocess` as a linear operator on model velocities,
and the correlation it gives white position noise (for the standard errors).

The fitted model is compared with the data as the data were processed, which removes their
bias: a 10 Hz filter turns a Beta(2, 4) profile of 0.5 s into a Beta(2.3, 4.9)-like one, and
central differences at 100 Hz bias b by 5 %.
"""

from __future__ import annotations

import functools
from typing import Optional

import numpy as np

from .. import _core

__all__ = ["ModelFilter", "model_filter"]


@functools.lru_cache(maxsize=32)
def _butter(rate: float, cutoff: float, order: int) -> np.ndarray:
    """Second-order sections (k, 6) of scipy's Butterworth low-pass, as preprocess uses it."""
    from scipy.signal import butter

    return np.ascontiguousarray(butter(int(order), float(cutoff), fs=float(rate), output="sos"))


@functools.lru_cache(maxsize=32)
def filter_response(rate: float, cutoff: Optional[float], order: int) -> np.ndarray:
    """Impulse response (odd length, symmetric) of the zero-phase Butterworth low-pass
    (sosfiltfilt of butter(order, cutoff)) at ``rate`` Hz, truncated below 1e-10 of its peak;
    ``[1.0]`` without a filter."""
    from scipy.signal import sosfiltfilt

    if not cutoff:
        return np.ones(1)
    half = int(20 * rate / cutoff) + 20
    impulse = np.zeros(2 * half + 1)
    impulse[half] = 1.0
    response = sosfiltfilt(_butter(rate, cutoff, order), impulse, padlen=0)
    keep = np.nonzero(np.abs(response) > 1e-10 * np.abs(response).max())[0]
    width = int(max(half - keep[0], keep[-1] - half))
    response = response[half - width:half + width + 1]
    return 0.5 * (response + response[::-1])


@functools.lru_cache(maxsize=64)
def _noise_scale(rate: float, cutoff, order: int, central: bool) -> float:
    response = filter_response(rate, cutoff, order)
    if central:
        response = np.convolve(response, np.array([0.5, 0.0, -0.5]))
    return float(response @ response)


class ModelFilter:
    """The preprocessing of one recording as a linear operator on model velocities along the
    path (so it applies to the Jacobian columns too): for speeds the central difference, then
    the zero-phase Butterworth low-pass of ``order`` per pass at ``cutoff`` Hz (None: none).

    Inside a recording the zero-phase filter is a convolution with its symmetric impulse
    response; the model is at rest outside the movement, so zero padding is exact at the
    window's ends. A central difference of positions is the mean velocity over [t - h, t + h];
    Simpson's rule gives it from the model velocity as (v[i-1] + 4 v[i] + v[i+1]) / 6 with an
    O(h^4) error. The core applies both in one pass (``sos``, ``central``, ``pad``).

    Attributes
    ----------
    rate : float
        Sampling rate of the grid, Hz.
    cutoff : float or None
        Low-pass cutoff, Hz.
    order : int
        Butterworth order per pass.
    central : bool
        Speeds come from central differences of positions.
    sos : numpy.ndarray or None
        The filter's second-order sections, shape (k, 6).
    pad : int
        Zeros appended so that the forward pass's tail has decayed (< 1e-10) before the
        backward pass starts: the IIR forward-backward pass then equals the convolution.
    """

    def __init__(self, rate: float, cutoff: Optional[float], order: int, central: bool):
        self.rate, self.cutoff, self.order, self.central = float(rate), cutoff, int(order), central
        self.sos, self.pad = None, 0
        if cutoff:
            self.sos = _butter(self.rate, float(cutoff), self.order)
            self.pad = filter_response(self.rate, cutoff, self.order).size // 2 + 1

    def noise_adjoint(self, matrix: np.ndarray, positions_only: bool = False) -> np.ndarray:
        """M^T applied to the columns of ``matrix`` (n, m), zero-padded so that nothing
        spills: (n + 2 pad + 4, m). M maps white position noise to the processed speeds
        (filter after the central difference) or, ``positions_only``, positions (filter only);
        then J^T M M^T J = G^T G with G the result."""
        return _core.noise_adjoint(np.ascontiguousarray(matrix, dtype=np.float64), self.sos,
                                   self.pad, bool(self.central and not positions_only))

    def noise_scale(self, positions_only: bool = False) -> float:
        """(M M^T)_ii: the variance of processed white noise of unit variance."""
        return _noise_scale(self.rate, self.cutoff, self.order,
                            self.central and not positions_only)


@functools.lru_cache(maxsize=32)
def model_filter(rate: float, cutoff: Optional[float], order: int,
                 central: bool) -> Optional[ModelFilter]:
    """The (cached) preprocessing operator of a recording, or None when the preprocessing is
    the identity (no filter, no central difference)."""
    if not (cutoff or central):
        return None
    return ModelFilter(rate, cutoff, order, central)
