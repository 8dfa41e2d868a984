"""The fit window: the samples of the preprocessed kinematics that one fit uses.

The window is the segment widened by ``margin`` times its duration on each side, clipped
half-way to neighbouring segments; it is a contiguous run of the uniform kinematics grid (the
preprocessing operator needs the grid), of which the usable samples (finite speed and
positions) enter the fit.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from ..exceptions import DataError

__all__ = ["FitWindow", "fit_window"]


@dataclasses.dataclass(frozen=True, eq=False)
class FitWindow:
    """The samples of one fit.

    Attributes
    ----------
    grid : numpy.ndarray, shape (M,)
        The uniform times of the window, s.
    usable : numpy.ndarray of bool, shape (M,)
        Samples with a finite speed and finite positions.
    all_usable : bool
        Every sample of the window is usable.
    time, speed : numpy.ndarray, shape (n,)
        Times (s) and observed speed (m/s) of the usable samples.
    positions : numpy.ndarray, shape (n, dims)
        Observed (filtered) positions of the usable samples, m.
    rate : float
        Sampling rate of the grid, Hz.
    first, last : int
        Indices into ``time`` of the first and last usable sample inside the segment
        (``last < first`` when none is).
    """

    grid: np.ndarray
    usable: np.ndarray
    all_usable: bool
    time: np.ndarray
    speed: np.ndarray
    positions: np.ndarray
    rate: float
    first: int
    last: int

    @property
    def dims(self) -> int:
        """Number of position coordinates."""
        return self.positions.shape[1]

    @property
    def has_inside(self) -> bool:
        """Some usable sample lies inside the segment."""
        return self.last >= self.first


def fit_window(kinematics, segment, margin: float, neighbours: Sequence = ()) -> FitWindow:
    """The window of ``segment`` in ``kinematics`` (see the module docstring)."""
    time = np.asarray(kinematics.time, dtype=float)
    onset, offset = float(segment.onset), float(segment.offset)
    span = offset - onset
    lo, hi = onset - margin * span, offset + margin * span
    for other in neighbours or ():
        if other.offset < onset:
            lo = max(lo, 0.5 * (other.offset + onset))
        elif other.onset > offset:
            hi = min(hi, 0.5 * (other.onset + offset))
    i0, i1 = int(time.searchsorted(lo, side="left")), int(time.searchsorted(hi, side="left"))
    i1 = min(max(i1, i0 + 1), time.size)
    grid = time[i0:i1]
    speed = np.asarray(kinematics.speed, dtype=float)[i0:i1]
    positions = np.asarray(kinematics.positions, dtype=float)
    if positions.ndim == 1:
        positions = positions[:, None]
    positions = positions[i0:i1]
    if math.isfinite(float(speed.sum()) + float(positions.sum())):
        # no NaN or infinity anywhere (either would make a sum non-finite)
        usable, all_usable = np.ones(speed.size, dtype=bool), True
        window_time = grid
    else:
        usable = np.isfinite(speed) & np.all(np.isfinite(positions), axis=1)
        all_usable = bool(usable.all())
        window_time, speed, positions = grid[usable], speed[usable], positions[usable]
    first = int(np.searchsorted(window_time, onset, side="left"))
    last = int(np.searchsorted(window_time, offset, side="right")) - 1
    return FitWindow(grid=grid, usable=usable, all_usable=all_usable, time=window_time,
                     speed=speed, positions=positions, rate=float(kinematics.rate),
                     first=first, last=last)


def require_enough_samples(window: FitWindow, segment, needed: int, model: str) -> float:
    """The window's peak speed; DataError if the window has fewer than ``needed`` usable
    samples or no movement."""
    if window.time.size < needed:
        raise DataError(f"the fit window of the segment {segment.onset:.4g}-{segment.offset:.4g} s "
                        f"holds {window.time.size} usable samples, fewer than the "
                        f"{needed} needed for model {model!r}", "positions")
    peak_speed = float(window.speed.max())
    if not peak_speed > 0:
        raise DataError("the speed is zero throughout the segment: no movement", "positions")
    return peak_speed
