"""Preprocessing of recorded positions: outliers, resampling, gaps, filtering, speed.

:func:`preprocess` turns raw samples (irregular time stamps, NaN where missing) into
:class:`Kinematics` on a uniform time grid, in this order:

1. **Jumps** (``max_speed``, ``jump_ratio``): samples joined to a neighbour by a step faster
   than ``max_speed`` (default 10 m/s, far beyond any reaching movement, whose peak speeds are
   below 3 m/s) are masked, repeatedly, until no such step is left. A *stale first (or last)
   frame* -- the first sample far from the rest, followed by samples at rest -- is masked when
   the first step is more than ``jump_ratio`` (default 10) times faster than the median of the
   next five steps and faster than ``min_jump_speed`` (default 0.1 m/s). Both are counted in
   ``Kinematics.jumps``.
2. **Resampling** to ``rate`` (default: one over the median time step) on the grid
   ``t0 + k / rate``, by shape-preserving piecewise-cubic (PCHIP) interpolation through the
   valid samples (``interpolation="linear"`` or ``"cubic"`` as alternatives). Samples already
   on the grid are returned exactly; linear signals are reproduced exactly by all three.
3. **Gaps**: a grid point is interpolated only if the valid samples around it are at most
   ``max_gap`` (default 0.05 s) apart. Longer gaps stay NaN and are listed in
   ``Kinematics.gaps`` (refused); segmentation rejects movements that contain them.
4. **Filtering**: zero-phase low-pass Butterworth (``scipy.signal.butter`` as second-order
   sections + ``scipy.signal.sosfiltfilt``), ``filter_order`` 2, ``cutoff`` 10 Hz by default,
   applied to each run of valid samples separately. Forward-backward filtering squares the
   magnitude response: the effective order doubles (4 for the default) and the gain at
   ``cutoff`` is 1/2 (-6 dB), not 1/sqrt(2). ``cutoff=None`` skips filtering.
5. **Differentiation**: ``"central"`` (default): second-order central differences
   (``numpy.gradient``) of the filtered positions -- after a 10 Hz low-pass the signal is
   smooth, the central difference is exact for quadratics and its gain error
   ``sin(w dt) / (w dt)`` is below 0.4 % at 2 Hz even at 85 Hz sampling, and it adds no
   parameter. ``"savgol"``: the derivative of local cubic least-squares fits
   (``scipy.signal.savgol_filter``, window ``savgol_window`` s, default 0.05 s) -- a further
   smoothing, useful with ``cutoff=None``.

Units: positions in metres give speeds in m/s, and ``max_speed``/``min_jump_speed`` are in
m/s; with other units scale them accordingly.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _validation
from ._validation import _short
from .exceptions import ArgumentTypeError, DataError, InvalidArgumentError, TooLargeError
from .recordings.recording import float_array

__all__ = ["Kinematics", "Gap", "preprocess", "check_options", "DEFAULTS",
           "MAX_RESAMPLED_SAMPLES"]

DEFAULTS = {
    "cutoff": 10.0,
    "filter_order": 2,
    "max_gap": 0.05,
    "differentiation": "central",
    "interpolation": "pchip",
    "max_speed": 10.0,
    "jump_ratio": 10.0,
    "min_jump_speed": 0.1,
    "savgol_window": 0.05,
}
"""Documented defaults of :func:`preprocess`."""

MIN_SAMPLES = 4
"""Fewest valid samples :func:`preprocess` accepts."""

MAX_RESAMPLED_SAMPLES = 2_000_000
"""Most samples of the uniform grid :func:`preprocess` resamples to (33 minutes at 1 kHz,
2.2 hours at 250 Hz); more is a :class:`~reachplan.exceptions.TooLargeError`. A call on 3-D
positions peaks at 0.3 to 0.45 kB per grid sample, so the limit keeps it below about 1 GB."""

MAX_FILTER_ORDER = 8
"""Highest Butterworth order per pass."""

DIFFERENTIATIONS = ("central", "savgol")
INTERPOLATIONS = ("pchip", "linear", "cubic")


@dataclass(frozen=True)
class Gap:
    """A stretch of missing samples.

    Attributes
    ----------
    start, end : float
        Times of the last valid sample before and the first valid sample after the gap, s
        (the recording's first/last time stamp for a gap at an edge).
    duration : float
        ``end - start``, s.
    filled : bool
        True if interpolated (``duration <= max_gap``), False if refused (left NaN).
    edge : bool
        True if the gap touches the start or end of the recording (never interpolated).
    """

    start: float
    end: float
    duration: float
    filled: bool
    edge: bool = False


@dataclass(frozen=True)
class Kinematics:
    """Preprocessed kinematics on a uniform time grid.

    Attributes
    ----------
    time : ndarray, shape (M,)
        Uniform time grid, s, spacing ``1 / rate``.
    positions : ndarray, shape (M, dims)
        Filtered positions (gaps interpolated; NaN where refused).
    velocity : ndarray, shape (M, dims)
        Time derivative of ``positions`` (units per s).
    speed : ndarray, shape (M,)
        Euclidean norm of ``velocity``; NaN where unknown.
    rate : float
        Sampling rate of the grid, Hz.
    cutoff : float or None
        Low-pass cutoff, Hz (None: unfiltered).
    unfiltered : ndarray, shape (M, dims)
        Resampled positions before filtering (same NaN pattern).
    filter_order : int
        Butterworth order per pass (effective order ``2 * filter_order``).
    differentiation : str
        ``"central"`` or ``"savgol"``.
    max_gap : float
        Longest interpolated gap, s.
    gaps : tuple of Gap
        Every stretch of missing raw samples, filled or refused.
    jumps : tuple of int
        Indices of raw samples masked as implausible jumps.
    raw_samples : int
        Number of input samples.
    missing_samples : int
        Input samples that were missing (NaN) before jump masking.
    """

    time: np.ndarray
    positions: np.ndarray
    velocity: np.ndarray
    speed: np.ndarray
    rate: float
    cutoff: float | None
    unfiltered: np.ndarray = field(repr=False, default=None)
    filter_order: int = 2
    differentiation: str = "central"
    max_gap: float = 0.05
    gaps: tuple = ()
    jumps: tuple = ()
    raw_samples: int = 0
    missing_samples: int = 0

    def __post_init__(self):
        for name in ("time", "positions", "velocity", "speed", "unfiltered"):
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    def __setstate__(self, state):  # unpickled arrays stay read-only
        self.__dict__.update(state)
        self.__post_init__()

    @property
    def dims(self) -> int:
        return int(self.positions.shape[1])

    @property
    def valid(self) -> np.ndarray:
        """Boolean mask (M,) of grid points with a known speed."""
        return np.isfinite(self.speed)

    @property
    def refused_gaps(self) -> tuple:
        """Interior gaps longer than ``max_gap`` (left NaN)."""
        return tuple(g for g in self.gaps if not g.filled and not g.edge)

    def __repr__(self) -> str:
        peak = float(np.nanmax(self.speed)) if np.isfinite(self.speed).any() else math.nan
        return (
            f"Kinematics(samples={self.time.size}, dims={self.dims}, rate={self.rate:.4g} Hz, "
            f"cutoff={self.cutoff}, peak_speed={peak:.4g}, gaps={len(self.gaps)} "
            f"({len(self.refused_gaps)} refused), jumps={len(self.jumps)})"
        )


# --------------------------------------------------------------------------------------------
# argument checks


def _number(name: str, value, *, allow_none: bool = False, minimum_inclusive: bool = False):
    """A finite real number > 0 (>= 0 with ``minimum_inclusive``), or None if allowed."""
    if value is None and allow_none:
        return None
    number = _validation.real(name, value)
    if not math.isfinite(number) or number < 0 or (number == 0 and not minimum_inclusive):
        requirement = ">= 0 and finite" if minimum_inclusive else "positive and finite"
        raise InvalidArgumentError(
            f"{name} must be {requirement}{' or None' if allow_none else ''}, got {value!r}",
            name)
    return number


def _choice(name: str, value, choices: tuple) -> str:
    if not isinstance(value, str):
        raise ArgumentTypeError(
            f"{name} must be one of {', '.join(map(repr, choices))}, got {_short(value)}", name)
    if value not in choices:
        raise InvalidArgumentError(
            f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}", name)
    return value


def check_options(
    *,
    rate=None,
    cutoff=DEFAULTS["cutoff"],
    filter_order=DEFAULTS["filter_order"],
    max_gap=DEFAULTS["max_gap"],
    differentiation=DEFAULTS["differentiation"],
    interpolation=DEFAULTS["interpolation"],
    max_speed=DEFAULTS["max_speed"],
    jump_ratio=DEFAULTS["jump_ratio"],
    min_jump_speed=DEFAULTS["min_jump_speed"],
    savgol_window=DEFAULTS["savgol_window"],
) -> dict:
    """Check the options of :func:`preprocess` without data; returns them in canonical form.

    :func:`preprocess` runs exactly these checks, so a caller (the ``reachplan fit`` command
    line, a batch) can refuse bad options before reading any recording. Wrong types (strings,
    bools, ...) are an :class:`ArgumentTypeError`, bad values an :class:`InvalidArgumentError`,
    each naming the option, the requirement and the value. The only check that needs data is
    ``cutoff`` against the Nyquist frequency of the default ``rate`` (one over the median time
    step): with ``rate`` given, it is made here too.

    Returns
    -------
    dict
        The ten options, numbers as floats, ``filter_order`` as an int.
    """
    checked = {
        "rate": _number("rate", rate, allow_none=True),
        "cutoff": _number("cutoff", cutoff, allow_none=True),
        "filter_order": _validation.integer("filter_order", filter_order),
        "max_gap": _number("max_gap", max_gap),
        "differentiation": _choice("differentiation", differentiation, DIFFERENTIATIONS),
        "interpolation": _choice("interpolation", interpolation, INTERPOLATIONS),
        "max_speed": _number("max_speed", max_speed, allow_none=True),
        "jump_ratio": _number("jump_ratio", jump_ratio, allow_none=True),
        "min_jump_speed": _number("min_jump_speed", min_jump_speed, minimum_inclusive=True),
        "savgol_window": _number("savgol_window", savgol_window),
    }
    if not 1 <= checked["filter_order"] <= MAX_FILTER_ORDER:
        raise InvalidArgumentError(
            f"filter_order must be an integer from 1 to {MAX_FILTER_ORDER}, got "
            f"{checked['filter_order']}", "filter_order")
    if checked["rate"] is not None:
        _check_nyquist(checked["cutoff"], checked["rate"], InvalidArgumentError)
    return checked


def _check_nyquist(cutoff, rate: float, error_class) -> None:
    """``cutoff < rate / 2``; an InvalidArgumentError for a given rate, a DataError for the
    rate of the data (one over the median time step)."""
    if cutoff is not None and cutoff >= rate / 2:
        of = "" if error_class is InvalidArgumentError else " of the data"
        raise error_class(
            f"cutoff must be below the Nyquist frequency{of} rate / 2 = {rate / 2:.4g} Hz, got "
            f"{cutoff!r} Hz",
            "cutoff",
        )


def _grid_size(t0: float, t1: float, rate: float, rate_given: bool) -> int:
    """Samples of the uniform grid ``t0 + k / rate`` up to ``t1``, at most
    :data:`MAX_RESAMPLED_SAMPLES` (TooLargeError naming ``rate`` if it was given, else
    ``time``: a corrupt time stamp makes the span huge)."""
    span = t1 - t0
    exact = span * rate
    if not (math.isfinite(exact) and exact + 1 <= MAX_RESAMPLED_SAMPLES):
        name = "rate" if rate_given else "time"
        raise TooLargeError(
            f"{name}: the resampled grid (rate * (time[-1] - time[0]) + 1 samples) must hold at "
            f"most {MAX_RESAMPLED_SAMPLES:,} samples, got {exact + 1:.4g} (rate {rate:.6g} Hz "
            f"over {span:.6g} s"
            + ("" if rate_given else "; the rate is one over the median time step, so a time "
               "stamp far from the others, e.g. a corrupt one, makes the span huge") + ")",
            name,
        )
    return int(math.floor(exact + 1e-6)) + 1


def _inputs(time, positions) -> tuple[np.ndarray, np.ndarray, bool]:
    if positions is None and hasattr(time, "time") and hasattr(time, "positions"):
        time, positions = time.time, time.positions  # a Recording
    t = float_array("time", time)
    x = float_array("positions", positions)
    if t.ndim != 1:
        raise DataError(f"time must be 1-D (N,), got shape {t.shape}", "time")
    if t.size == 0:
        raise DataError("time must hold samples, got an empty array (empty recording)", "time")
    scalar = x.ndim == 1
    if scalar:
        x = x[:, None]
    if x.ndim != 2 or x.shape[0] != t.size:
        raise DataError(
            f"positions must have shape (N,) or (N, dims) with N = len(time) = {t.size}, got "
            f"{x.shape}",
            "positions",
        )
    if x.shape[1] == 0:
        raise DataError("positions must have at least one coordinate, got shape " f"{x.shape}", "positions")
    steps = _validation.increasing_times(t)
    if np.isinf(x).any():
        index = int(np.flatnonzero(np.isinf(x).any(axis=1))[0])
        raise DataError(f"positions must be finite or NaN, got inf at sample {index}", "positions")
    x = x.copy()
    x[np.isnan(x).any(axis=1)] = np.nan
    return t, x, scalar


# --------------------------------------------------------------------------------------------
# steps


def _mask_jumps(t, x, valid, max_speed, jump_ratio, min_jump_speed) -> list[int]:
    """Mask implausible jumps in place (``valid`` updated); returns masked indices."""
    masked: list[int] = []
    if max_speed is not None:
        for _ in range(50):
            index = np.flatnonzero(valid)
            if index.size < 2:
                break
            step = np.linalg.norm(np.diff(x[index], axis=0), axis=1) / np.diff(t[index])
            fast = step > max_speed
            if not fast.any():
                break
            # a spike: both steps around a sample are too fast -> mask that sample only
            spike = np.zeros(index.size, dtype=bool)
            spike[1:-1] = fast[:-1] & fast[1:]
            if spike.any():
                bad = index[spike]
            else:  # an isolated too-fast step (e.g. a held value jumping): mask both ends
                k = np.flatnonzero(fast)
                bad = np.unique(np.concatenate([index[k], index[k + 1]]))
            valid[bad] = False
            masked.extend(bad.tolist())
    if jump_ratio is not None:
        for reverse in (False, True):
            for _ in range(3):  # at most three stale frames at each edge
                index = np.flatnonzero(valid)
                if index.size < 8:
                    break
                ends = index[::-1][:7] if reverse else index[:7]
                step = np.linalg.norm(np.diff(x[ends], axis=0), axis=1) / np.abs(np.diff(t[ends]))
                following = float(np.median(step[1:6]))
                if step[0] > min_jump_speed and step[0] > jump_ratio * following:
                    valid[ends[0]] = False
                    masked.append(int(ends[0]))
                else:
                    break
    return sorted(set(masked))


def _gaps(t, valid, max_gap) -> list[Gap]:
    """Stretches of invalid raw samples and intervals between valid samples > max_gap."""
    gaps: list[Gap] = []
    index = np.flatnonzero(valid)
    if index[0] > 0:
        gaps.append(Gap(float(t[0]), float(t[index[0]]), float(t[index[0]] - t[0]), False, True))
    intervals = np.diff(t[index])
    missing_between = np.diff(index) > 1
    long = intervals > max_gap
    for k in np.flatnonzero(missing_between | long):
        start, end = float(t[index[k]]), float(t[index[k + 1]])
        gaps.append(Gap(start, end, end - start, bool(end - start <= max_gap), False))
    if index[-1] < t.size - 1:
        gaps.append(
            Gap(float(t[index[-1]]), float(t[-1]), float(t[-1] - t[index[-1]]), False, True)
        )
    return gaps


def _resample(t, x, valid, grid, max_gap, interpolation) -> np.ndarray:
    from scipy.interpolate import CubicSpline, PchipInterpolator

    tv, xv = t[valid], x[valid]
    if interpolation == "linear":
        out = np.column_stack([np.interp(grid, tv, xv[:, k]) for k in range(xv.shape[1])])
    elif interpolation == "pchip":
        out = PchipInterpolator(tv, xv, axis=0, extrapolate=False)(grid)
    else:
        out = CubicSpline(tv, xv, axis=0, extrapolate=False)(grid)
    # keep only grid points whose bracketing valid samples are at most max_gap apart;
    # grid points within a rounding error of a valid sample take that sample exactly
    right = np.searchsorted(tv, grid, side="left")
    last = tv.size - 1
    tolerance = 1e-9 * float(np.median(np.diff(grid))) if grid.size > 1 else 0.0
    near_right = (right <= last) & (np.abs(tv[np.minimum(right, last)] - grid) <= tolerance)
    near_left = (right >= 1) & (np.abs(tv[np.maximum(right - 1, 0)] - grid) <= tolerance)
    nearest = np.where(near_right, np.minimum(right, last), np.maximum(right - 1, 0))
    exact = near_right | near_left
    inside = (right > 0) & (right <= last)
    span = np.where(inside, tv[np.minimum(right, last)] - tv[np.maximum(right - 1, 0)], np.inf)
    keep = exact | (inside & (span <= max_gap * (1 + 1e-9)))
    out[~keep] = np.nan
    out[exact] = xv[nearest[exact]]
    return out


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Half-open index ranges [i, j) of consecutive True values."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def _filter(x, rate, cutoff, order) -> np.ndarray:
    from scipy.signal import butter, sosfiltfilt

    if cutoff is None:
        return x.copy()
    sos = butter(order, cutoff, btype="low", fs=rate, output="sos")
    out = np.full_like(x, np.nan)
    valid = ~np.isnan(x).any(axis=1)
    # scipy's default padding (3 * (2 * sections + 1) samples) is shorter than the filter's
    # transient at high rates; pad by three cutoff periods so the edges stay undistorted
    default_pad = max(3 * (2 * len(sos) + 1), int(math.ceil(3.0 * rate / cutoff)))
    for i, j in _runs(valid):
        n = j - i
        if n < 2:
            out[i:j] = x[i:j]
            continue
        out[i:j] = sosfiltfilt(sos, x[i:j], axis=0, padlen=min(default_pad, n - 1))
    return out


def _differentiate(x, rate, method, window) -> np.ndarray:
    from scipy.signal import savgol_filter

    out = np.full_like(x, np.nan)
    valid = ~np.isnan(x).any(axis=1)
    dt = 1.0 / rate
    length = max(5, int(round(window * rate)) | 1) if method == "savgol" else 0
    for i, j in _runs(valid):
        n = j - i
        if n < 2:
            continue
        if method == "savgol" and n >= 5:
            w = min(length, n if n % 2 else n - 1)
            out[i:j] = savgol_filter(x[i:j], w, min(3, w - 2), deriv=1, delta=dt, axis=0)
        else:
            out[i:j] = np.gradient(x[i:j], dt, axis=0, edge_order=2 if n >= 3 else 1)
    return out


# --------------------------------------------------------------------------------------------


def preprocess(
    time,
    positions=None,
    *,
    rate=None,
    cutoff=10.0,
    filter_order=2,
    max_gap=0.05,
    differentiation="central",
    interpolation="pchip",
    max_speed=10.0,
    jump_ratio=10.0,
    min_jump_speed=0.1,
    savgol_window=0.05,
) -> Kinematics:
    """Resample, fill short gaps, low-pass filter and differentiate a recording.

    Parameters
    ----------
    time : array_like, shape (N,), or Recording
        Time stamps, s, strictly increasing (irregular spacing allowed). A
        :class:`~reachplan.recordings.Recording` may be passed instead of ``time`` and
        ``positions``.
    positions : array_like, shape (N,) or (N, dims)
        Positions (m for the default speed limits), NaN where a sample is missing.
    rate : float, optional
        Rate of the uniform output grid, Hz. Default: one over the median time step.
    cutoff : float or None
        Low-pass cutoff, Hz (default 10); must be below ``rate / 2``. None: no filter.
    filter_order : int
        Butterworth order of each pass (default 2; zero-phase filtering doubles it to 4).
    max_gap : float
        Longest gap between valid samples that is interpolated, s (default 0.05). Longer gaps
        stay NaN.
    differentiation : {"central", "savgol"}
        Velocity by central differences (default) or a Savitzky-Golay derivative.
    interpolation : {"pchip", "linear", "cubic"}
        Interpolant used for resampling and short gaps (default PCHIP).
    max_speed : float or None
        Steps between samples faster than this (m/s) are implausible: both samples are
        masked, repeatedly. Default 10 m/s; None disables.
    jump_ratio, min_jump_speed : float or None
        Stale-edge-frame test (see module docstring); ``jump_ratio=None`` disables.
    savgol_window : float
        Window of the Savitzky-Golay derivative, s (default 0.05).

    Returns
    -------
    Kinematics

    Raises
    ------
    ArgumentTypeError
        Times, positions or options of the wrong type (strings, booleans, ...).
    InvalidArgumentError
        An option out of its range (see :func:`check_options`), a cutoff at or above the
        Nyquist frequency ``rate / 2``.
    TooLargeError
        A resampled grid of more than :data:`MAX_RESAMPLED_SAMPLES` samples (a huge ``rate``,
        or a corrupt time stamp far from the others).
    DataError
        Empty input, shapes that do not match, time not increasing, all samples missing, fewer
        than 4 valid samples.
    """
    if positions is None and hasattr(time, "time") and hasattr(time, "positions"):
        where = time.source or "recording"
        stem = Path(where).stem
        if time.trial is not None and not re.search(rf"(^|\D){re.escape(str(time.trial))}$", stem):
            where = f"{where} (trial {time.trial!r})"
        try:
            return preprocess(
                time.time, time.positions, rate=rate, cutoff=cutoff, filter_order=filter_order,
                max_gap=max_gap, differentiation=differentiation, interpolation=interpolation,
                max_speed=max_speed, jump_ratio=jump_ratio, min_jump_speed=min_jump_speed,
                savgol_window=savgol_window,
            )
        except DataError as error:  # name the recording in the message
            raise DataError(f"{where}: {error}", error.argument) from None
    options = check_options(
        rate=rate, cutoff=cutoff, filter_order=filter_order, max_gap=max_gap,
        differentiation=differentiation, interpolation=interpolation, max_speed=max_speed,
        jump_ratio=jump_ratio, min_jump_speed=min_jump_speed, savgol_window=savgol_window)
    rate_given = options["rate"] is not None
    cutoff, filter_order, max_gap = options["cutoff"], options["filter_order"], options["max_gap"]
    differentiation, interpolation = options["differentiation"], options["interpolation"]
    max_speed, jump_ratio = options["max_speed"], options["jump_ratio"]
    min_jump_speed, savgol_window = options["min_jump_speed"], options["savgol_window"]
    t, x, _ = _inputs(time, positions)

    valid = ~np.isnan(x).any(axis=1)
    missing = int((~valid).sum())
    if not valid.any():
        raise DataError(f"positions: all {t.size} samples are missing (NaN)", "positions")
    if valid.sum() < MIN_SAMPLES:
        raise DataError(
            f"positions: too few valid samples: {int(valid.sum())} < {MIN_SAMPLES}", "positions"
        )
    jumps = _mask_jumps(t, x, valid, max_speed, jump_ratio, min_jump_speed)
    if valid.sum() < MIN_SAMPLES:
        raise DataError(
            f"positions: too few valid samples after masking {len(jumps)} implausible jumps: "
            f"{int(valid.sum())} < {MIN_SAMPLES}",
            "positions",
        )
    rate = options["rate"] if rate_given else float(1.0 / np.median(np.diff(t)))
    if not rate_given:
        _check_nyquist(cutoff, rate, DataError)
    count = _grid_size(float(t[0]), float(t[-1]), rate, rate_given)
    grid = t[0] + np.arange(count) / rate
    gaps = _gaps(t, valid, max_gap)
    resampled = _resample(t, x, valid, grid, max_gap, interpolation)
    if np.isnan(resampled).all():
        raise DataError("positions: no valid samples on the resampled grid", "positions")
    filtered = _filter(resampled, rate, cutoff, int(filter_order))
    velocity = _differentiate(filtered, rate, differentiation, savgol_window)
    speed = np.linalg.norm(velocity, axis=1)
    return Kinematics(
        time=grid,
        positions=filtered,
        velocity=velocity,
        speed=speed,
        rate=rate,
        cutoff=cutoff,
        unfiltered=resampled,
        filter_order=int(filter_order),
        differentiation=differentiation,
        max_gap=max_gap,
        gaps=tuple(gaps),
        jumps=tuple(jumps),
        raw_samples=int(t.size),
        missing_samples=missing,
    )
