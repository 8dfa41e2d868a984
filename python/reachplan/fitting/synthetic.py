"""Synthetic recordings for tests, benchmarks and tutorials: a planned movement sampled like
a motion-capture system (rest before and after, white position noise, optional missing
samples and time-stamp jitter)."""

from __future__ import annotations

import numpy as np

from .. import _validation

__all__ = ["synthetic_recording"]


def synthetic_recording(trajectory, *, rate=250.0, noise=0.0002, rest=0.4, jitter=0.0,
                        missing=0.0, rng=None):
    """Sample ``trajectory`` like a recording.

    Parameters
    ----------
    trajectory : reachplan.Trajectory
        The movement (its ``start_time`` may be anything; samples run from ``start_time -
        rest`` to ``end_time + rest``).
    rate : float
        Sampling rate, Hz.
    noise : float
        Standard deviation of the white noise added to every coordinate, m (default 0.2 mm,
        typical of optical motion capture).
    rest : float
        Rest recorded before and after the movement, s.
    jitter : float
        Standard deviation of the time-stamp jitter as a fraction of the sampling interval.
    missing : float
        Fraction of samples set to NaN (occlusions, in short runs).
    rng : numpy.random.Generator or int, optional

    Returns
    -------
    (t, positions) : numpy.ndarray (N,), numpy.ndarray (N, dims) or (N,)
    """
    rng = np.random.default_rng(rng)
    rate = _validation.positive("rate", rate)
    t = np.arange(trajectory.start_time - rest, trajectory.end_time + rest, 1.0 / rate)
    if jitter:
        t = t + rng.normal(0.0, jitter / rate, t.size)
        t.sort()
    x = np.array(trajectory(t), dtype=float)
    x = x + rng.normal(0.0, noise, x.shape)
    if missing:
        count = int(missing * t.size)
        for start in rng.integers(0, t.size - 3, max(count // 3, 1)):
            x[start:start + 3] = np.nan
    return t, x
