"""Segmentation of a speed profile into movements: onset, offset, and why each was kept.

A *movement* is a stretch where the speed is at or above ``threshold * peak`` (default 5 % of
the recording's peak speed). Its onset and offset are the threshold crossings, located by
linear interpolation between the two samples around each crossing (so they are not tied to the
sample grid); ``onset_index``/``offset_index`` are the first and last samples at or above the
threshold. Missing speed (NaN, a refused gap) next to a supra-threshold stretch is part of it,
so a movement never silently ends at a gap.

With ``dwell > 0`` two stretches separated by less than ``dwell`` seconds below threshold are
one movement (a brief dip does not end it), and a movement needs ``dwell`` seconds of
sub-threshold speed before its onset and after its offset inside the recording.

Every candidate comes back as a :class:`Segment` with ``accepted`` and a human-readable
``reason``. Rejection reasons, checked in this order:

- ``"touches the start of the recording"`` / ``"touches the end of the recording"``: the onset
  or offset is not observed;
- ``"contains a gap of 0.12 s"``: missing samples inside the movement;
- ``"too short: 0.04 s < min_duration 0.1 s"``;
- ``"peak speed 0.002 m/s below min_peak_speed 0.05 m/s"``;
- ``"peak speed 0.011 m/s is within the noise: < 20 x the rest speed 0.0009 m/s"`` (only when
  ``min_peak_speed`` is None: the rest speed is the smallest root-mean-square speed over any
  window of ``max(dwell, 0.1)`` s -- the noise level of the quietest stretch);
- ``"less than dwell 0.1 s below threshold before onset (0.06 s)"`` (or after offset).

The shortening effect of the threshold: for a minimum-jerk movement of duration T and
amplitude L, the speed ``30 L/T s^2 (1 - s)^2`` is ``16 s^2 (1 - s)^2`` times its peak
``15/8 L/T``, so it crosses 5 % of the peak at ``s = (1 - sqrt(1 - sqrt(0.05))) / 2 = 0.05943``
and ``1 - 0.05943``. The segmented duration is ``0.88113 T``, the distance covered between onset
and offset ``0.99617 L``, and Vmax * T / L reads ``1.875 * 0.88113 / 0.99617 = 1.6585``, not
1.875 (see ``docs/data.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from . import _validation
from ._validation import _short
from .exceptions import ArgumentTypeError, DataError, InvalidArgumentError
from .recordings.recording import float_array

__all__ = ["Segment", "segment_movements", "find_movements", "primary_movement",
           "check_options", "DEFAULTS"]

DEFAULTS = {
    "threshold": 0.05,
    "min_duration": 0.1,
    "dwell": 0.0,
    "min_peak_speed": None,
    "noise_ratio": 20.0,
}
"""Documented defaults of :func:`segment_movements`."""

PRIMARY_CRITERIA = ("peak_speed", "amplitude", "duration", "first")
"""Values of ``by=`` of :func:`primary_movement`."""


@dataclass(frozen=True)
class Segment:
    """One candidate movement found by :func:`segment_movements`.

    Attributes
    ----------
    onset, offset : float
        Threshold-crossing times, s (interpolated between samples).
    onset_index, offset_index : int
        First and last sample (into the time array given) at or above the threshold.
    peak_speed : float
        Peak speed inside the movement (units of the speed given, m/s for metres).
    peak_time : float
        Time of the peak speed, s.
    accepted : bool
        Whether the movement passed every check.
    reason : str
        Why it was accepted or rejected, human-readable.
    threshold_speed : float
        Speed threshold used (``threshold * recording peak``).
    amplitude : float
        Distance between the positions at the onset and offset times (linearly interpolated
        between samples; NaN unless positions were given, as in :func:`find_movements`).
    """

    onset: float
    offset: float
    onset_index: int
    offset_index: int
    peak_speed: float
    peak_time: float
    accepted: bool
    reason: str
    threshold_speed: float = math.nan
    amplitude: float = math.nan

    @property
    def duration(self) -> float:
        """``offset - onset``, s."""
        return self.offset - self.onset

    @property
    def slice(self) -> slice:
        """Index slice ``onset_index : offset_index + 1``."""
        return slice(self.onset_index, self.offset_index + 1)


NO_MOVEMENT_SPEED = 1e-10
"""Peak speeds at or below this (units/s) mean constant positions: rounding, not movement."""


def _real(name, value, *, allow_none=False, minimum=0.0, inclusive=True):
    if value is None and allow_none:
        return None
    number = _validation.real(name, value)
    ok = math.isfinite(number) and (number >= minimum if inclusive else number > minimum)
    if not ok:
        op = ">=" if inclusive else ">"
        raise InvalidArgumentError(f"{name} must be finite and {op} {minimum}, got {value!r}", name)
    return number


def check_options(
    *,
    threshold=DEFAULTS["threshold"],
    min_duration=DEFAULTS["min_duration"],
    dwell=DEFAULTS["dwell"],
    min_peak_speed=DEFAULTS["min_peak_speed"],
    noise_ratio=DEFAULTS["noise_ratio"],
) -> dict:
    """Check the options of :func:`segment_movements` without data; returns them as floats
    (``min_peak_speed`` may stay None).

    :func:`segment_movements` runs exactly these checks, so a caller can refuse bad options
    before reading any recording: wrong types (strings, bools, ...) are an
    :class:`ArgumentTypeError`, bad values an :class:`InvalidArgumentError`, each naming the
    option, the requirement and the value.
    """
    threshold = _real("threshold", threshold, minimum=0.0, inclusive=False)
    if threshold >= 1:
        raise InvalidArgumentError(f"threshold must be in (0, 1), got {threshold!r}", "threshold")
    return {
        "threshold": threshold,
        "min_duration": _real("min_duration", min_duration),
        "dwell": _real("dwell", dwell),
        "min_peak_speed": _real("min_peak_speed", min_peak_speed, allow_none=True),
        "noise_ratio": _real("noise_ratio", noise_ratio),
    }


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def _crossing(t, v, i, j, level) -> float:
    """Time where v crosses level between samples i and j (linear interpolation)."""
    vi, vj = v[i], v[j]
    if not (np.isfinite(vi) and np.isfinite(vj)) or vi == vj:
        return float(t[j] if vj >= level else t[i])
    fraction = (level - vi) / (vj - vi)
    return float(t[i] + min(max(fraction, 0.0), 1.0) * (t[j] - t[i]))


def _longest_gap(finite: np.ndarray) -> int:
    return max((b - a for a, b in _runs(~finite)), default=0)


def _rest_speed(t, v, window: float) -> float:
    """Speed at rest: the smallest root-mean-square speed over any ``window`` seconds of valid
    samples (the RMS, unlike the median, is not fooled by the zero crossings of 1-D speed)."""
    step = float(np.median(np.diff(t)))
    width = max(3, int(round(window / step)))
    if v.size < width:
        return float(np.sqrt(np.nanmean(v**2)))
    finite = np.isfinite(v)
    squares = np.concatenate([[0.0], np.cumsum(np.where(finite, v, 0.0) ** 2)])
    holes = np.concatenate([[0], np.cumsum(~finite)])
    sums = squares[width:] - squares[:-width]  # moving sums over `width` samples, O(N)
    complete = (holes[width:] - holes[:-width]) == 0
    if not complete.any():
        return float(np.sqrt(np.nanmean(v**2)))
    return float(np.sqrt(max(np.min(sums[complete]), 0.0) / width))


def _fmt(value: float) -> str:
    return f"{value:.3g}"


def segment_movements(
    time,
    speed,
    *,
    threshold=0.05,
    min_duration=0.1,
    dwell=0.0,
    min_peak_speed=None,
    noise_ratio=20.0,
) -> list[Segment]:
    """Find movements in a speed profile.

    Parameters
    ----------
    time : array_like, shape (M,)
        Time stamps, s, strictly increasing (usually ``Kinematics.time``).
    speed : array_like, shape (M,)
        Speed, NaN where unknown (usually ``Kinematics.speed``).
    threshold : float
        Onset/offset threshold as a fraction of the recording's peak speed, in (0, 1)
        (default 0.05).
    min_duration : float
        Shortest accepted movement, s (default 0.1).
    dwell : float
        Time the speed must stay below threshold before onset and after offset, s; shorter
        dips merge neighbouring movements (default 0: no requirement, no merging).
    min_peak_speed : float, optional
        Smallest accepted peak speed (m/s for metres). Default None: a peak must exceed
        ``noise_ratio`` times the rest speed (the smallest RMS speed over any window of
        ``max(dwell, 0.1)`` s) instead.
    noise_ratio : float
        See ``min_peak_speed`` (default 20).

    Returns
    -------
    list of Segment
        In time order, accepted and rejected. A recording without any movement (constant
        positions) gives one rejected segment spanning it, with the reason.

    Raises
    ------
    ArgumentTypeError
        Arrays or options of the wrong type (strings, booleans, ...).
    InvalidArgumentError
        An option out of its range (see :func:`check_options`).
    DataError
        Shapes that differ, fewer than 3 samples, time not increasing, no finite speed.
    """
    options = check_options(threshold=threshold, min_duration=min_duration, dwell=dwell,
                            min_peak_speed=min_peak_speed, noise_ratio=noise_ratio)
    threshold, min_duration, dwell = (options["threshold"], options["min_duration"],
                                      options["dwell"])
    min_peak_speed, noise_ratio = options["min_peak_speed"], options["noise_ratio"]
    t = float_array("time", time)
    v = float_array("speed", speed)
    if t.ndim != 1 or v.shape != t.shape:
        raise DataError(
            f"time and speed must be 1-D arrays of equal length, got shapes {t.shape} and {v.shape}",
            "speed",
        )
    if t.size < 3:
        raise DataError(f"speed: too few samples to segment: {t.size} < 3", "speed")
    _validation.increasing_times(t)
    if (v[np.isfinite(v)] < 0).any():
        raise DataError("speed must be >= 0 (a norm), got negative values", "speed")
    finite = np.isfinite(v)
    if not finite.any():
        raise DataError("speed: every sample is NaN (nothing to segment)", "speed")
    peak = float(np.max(v[finite]))
    level = threshold * peak
    if peak <= NO_MOVEMENT_SPEED:
        return [
            Segment(
                float(t[0]), float(t[-1]), 0, t.size - 1, 0.0, float(t[0]), False,
                f"no movement: the speed is zero throughout (constant positions; peak "
                f"{peak:.3g} <= {NO_MOVEMENT_SPEED:g})",
                0.0,
            )
        ]
    above = finite & (v >= level)
    candidate = above | ~finite
    runs = [(i, j) for i, j in _runs(candidate) if above[i:j].any()]
    if dwell > 0 and len(runs) > 1:
        merged = [runs[0]]
        for i, j in runs[1:]:
            if t[i] - t[merged[-1][1] - 1] < dwell:
                merged[-1] = (merged[-1][0], j)
            else:
                merged.append((i, j))
        runs = merged
    rest = _rest_speed(t, v, max(dwell, 0.1))

    segments = []
    step = float(np.median(np.diff(t)))
    for i, j in runs:
        inside = np.arange(i, j)
        good = inside[above[inside]]
        first, last = int(good[0]), int(good[-1])
        onset = _crossing(t, v, first - 1, first, level) if first > 0 else float(t[first])
        offset = _crossing(t, v, last + 1, last, level) if last < t.size - 1 else float(t[last])
        values = np.where(finite[i:j], v[i:j], -np.inf)
        k = i + int(np.argmax(values))
        peak_speed, peak_time = float(v[k]), float(t[k])
        duration = offset - onset
        reason = None
        if i == 0 or not finite[:i].any():
            reason = "touches the start of the recording"
        elif j == t.size or not finite[j:].any():
            reason = "touches the end of the recording"
        elif not finite[first : last + 1].all():
            reason = f"contains a gap of {_fmt(_longest_gap(finite[first : last + 1]) * step)} s"
        elif not finite[i:first].all():
            reason = (
                f"starts after a gap of {_fmt(_longest_gap(finite[i:first]) * step)} s "
                f"(onset not observed)"
            )
        elif not finite[last + 1 : j].all():
            reason = (
                f"ends in a gap of {_fmt(_longest_gap(finite[last + 1 : j]) * step)} s "
                f"(offset not observed)"
            )
        elif duration < min_duration:
            reason = f"too short: {_fmt(duration)} s < min_duration {_fmt(min_duration)} s"
        elif min_peak_speed is not None and peak_speed < min_peak_speed:
            reason = (
                f"peak speed {_fmt(peak_speed)} m/s below min_peak_speed {_fmt(min_peak_speed)} m/s"
            )
        elif min_peak_speed is None and peak_speed < noise_ratio * rest:
            reason = (
                f"peak speed {_fmt(peak_speed)} m/s is within the noise: < {_fmt(noise_ratio)} x "
                f"the rest speed {_fmt(rest)} m/s"
            )
        elif dwell > 0:
            before = onset - float(t[0])
            after = float(t[-1]) - offset
            if before < dwell:
                reason = (
                    f"less than dwell {_fmt(dwell)} s below threshold before onset ({_fmt(before)} s)"
                )
            elif after < dwell:
                reason = (
                    f"less than dwell {_fmt(dwell)} s below threshold after offset ({_fmt(after)} s)"
                )
        accepted = reason is None
        if accepted:
            reason = (
                f"accepted: duration {_fmt(duration)} s, peak speed {_fmt(peak_speed)} m/s at "
                f"{_fmt(peak_time)} s, threshold {_fmt(level)} m/s"
            )
        segments.append(
            Segment(onset, offset, first, last, peak_speed, peak_time, accepted, reason, level)
        )
    return segments


_PREPROCESS = (
    "rate", "cutoff", "filter_order", "max_gap", "differentiation", "interpolation",
    "max_speed", "jump_ratio", "min_jump_speed", "savgol_window",
)


def find_movements(
    time,
    positions=None,
    *,
    threshold=0.05,
    min_duration=0.1,
    dwell=0.0,
    min_peak_speed=None,
    noise_ratio=20.0,
    min_amplitude=None,
    **preprocessing,
):
    """Preprocess a recording and segment it into movements.

    Parameters
    ----------
    time, positions
        As in :func:`reachplan.preprocess` (a Recording may be passed as ``time``).
    threshold, min_duration, dwell, min_peak_speed, noise_ratio
        As in :func:`segment_movements`.
    min_amplitude : float, optional
        Smallest accepted distance between the positions at onset and offset (m for metres);
        smaller movements are rejected with ``"amplitude 0.018 m below min_amplitude 0.05 m"``.
        Default None: no requirement.
    **preprocessing
        Options of :func:`reachplan.preprocess`: ``rate``, ``cutoff`` (10 Hz),
        ``filter_order`` (2), ``max_gap`` (0.05 s), ``differentiation`` ("central"),
        ``interpolation``, ``max_speed``, ``jump_ratio``, ``min_jump_speed``,
        ``savgol_window``.

    Returns
    -------
    (Kinematics, list of Segment)
        Segments carry ``amplitude``: the distance between the filtered positions at the onset
        and offset times.
    """
    from .preprocessing import preprocess

    unknown = sorted(set(preprocessing) - set(_PREPROCESS))
    if unknown:
        raise ArgumentTypeError(
            f"find_movements got unknown options {unknown}; preprocessing options are "
            f"{list(_PREPROCESS)}",
            unknown[0],
        )
    min_amplitude = _real("min_amplitude", min_amplitude, allow_none=True)
    check_options(threshold=threshold, min_duration=min_duration, dwell=dwell,
                  min_peak_speed=min_peak_speed, noise_ratio=noise_ratio)  # before the work
    kinematics = preprocess(time, positions, **preprocessing)
    segments = segment_movements(
        kinematics.time,
        kinematics.speed,
        threshold=threshold,
        min_duration=min_duration,
        dwell=dwell,
        min_peak_speed=min_peak_speed,
        noise_ratio=noise_ratio,
    )
    p = kinematics.positions
    out = []
    for segment in segments:
        ends = []
        for when in (segment.onset, segment.offset):
            ends.append([np.interp(when, kinematics.time, p[:, k]) for k in range(p.shape[1])])
        a, b = np.asarray(ends[0]), np.asarray(ends[1])
        amplitude = float(np.linalg.norm(b - a)) if np.isfinite(a).all() and np.isfinite(b).all() else math.nan
        segment = replace(segment, amplitude=amplitude)
        if segment.accepted and min_amplitude is not None and not amplitude >= min_amplitude:
            segment = replace(
                segment,
                accepted=False,
                reason=f"amplitude {_fmt(amplitude)} m below min_amplitude {_fmt(min_amplitude)} m",
            )
        out.append(segment)
    return kinematics, out


def primary_movement(segments, *, by="peak_speed"):
    """The main accepted movement of a recording, or None if none was accepted.

    Parameters
    ----------
    segments : sequence of Segment
    by : {"peak_speed", "amplitude", "duration", "first"}
        Criterion: the largest peak speed (default), amplitude or duration, or the first
        accepted movement in time.
    """
    if not isinstance(by, str) or by not in PRIMARY_CRITERIA:
        error = InvalidArgumentError if isinstance(by, str) else ArgumentTypeError
        raise error(
            f"by must be 'peak_speed', 'amplitude', 'duration' or 'first', got {_short(by)}", "by"
        )
    if isinstance(segments, Segment) or not hasattr(segments, "__iter__"):
        raise ArgumentTypeError(
            f"segments must be a sequence of Segment, got {_short(segments)}", "segments")
    segments = list(segments)
    for index, segment in enumerate(segments):
        if not isinstance(segment, Segment):
            raise ArgumentTypeError(
                f"segments must hold Segment objects, got {_short(segment)} at index {index}",
                "segments")
    accepted = [s for s in segments if s.accepted]
    if not accepted:
        return None
    if by == "first":
        return accepted[0]
    key = (lambda s: s.duration) if by == "duration" else (lambda s: getattr(s, by))
    return max(accepted, key=lambda s: (np.nan_to_num(key(s), nan=-np.inf)))
