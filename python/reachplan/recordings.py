"""Reading recorded movements: files (CSV/TSV, C3D), NumPy arrays and pandas DataFrames.

Everything read becomes a :class:`Recording`: time in seconds (strictly increasing, possibly
irregular), positions in metres of shape ``(N, dims)``, and NaN wherever a sample is missing.
Missing means a NaN in the file, a *sentinel* (motion-capture systems write occluded markers as
``0, 0, 0``), or a row flagged by an occlusion column. A missing sample is never treated as a
position.

Units are explicit: ``time_unit`` says what the time column holds (``"s"``, ``"ms"``, ``"us"``,
or the number of seconds per unit, e.g. ``1/250`` for frame numbers at 250 Hz) and
``length_unit`` what the coordinates hold (``"m"``, ``"cm"``, ``"mm"``, or the number of metres
per unit). Implausible results (a median time step above 1 s, coordinates spanning more than
10 m) raise a :class:`~reachplan.exceptions.DataError` that suggests the likely unit;
``check_units=False`` turns the check off.

Two presets describe the datasets under ``shared/data`` (see ``docs/data.md``)::

    read_recordings("par1_trial_0.csv", preset="tathum")     # Optotrak, 250 Hz, mm, no header
    read_recordings("rtgData.txt", preset="kinesis")          # grip point, 45 trials, long format
"""

from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping, Sequence

import numpy as np

from . import _validation
from .exceptions import ArgumentTypeError, DataError

__all__ = [
    "Recording",
    "read_recordings",
    "recordings_from_dataframe",
    "recording_from_arrays",
    "PRESETS",
    "TIME_UNITS",
    "LENGTH_UNITS",
]

TIME_UNITS: Mapping[str, float] = MappingProxyType({"s": 1.0, "ms": 1e-3, "us": 1e-6})
"""Seconds per unit for the named time units."""

LENGTH_UNITS: Mapping[str, float] = MappingProxyType({"m": 1.0, "cm": 1e-2, "mm": 1e-3})
"""Metres per unit for the named length units."""

#: Longest plausible median sampling interval (s) and largest plausible coordinate span (m)
#: for a recorded reaching movement; beyond them the unit is almost surely wrong.
MAX_MEDIAN_STEP = 1.0
MIN_MEDIAN_STEP = 1e-5
MAX_SPAN = 10.0


PRESETS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {
        # TAT-HUM Optotrak aiming (shared/data/tathum_aiming): no header, columns
        # time_s, optotrak_frame, x_mm, y_mm, z_mm; occlusions coded 0,0,0. The time_s column
        # is the PC clock (steps of 2 to 6 ms); the Optotrak frame counter is the exact 250 Hz
        # clock, so the preset takes the time from the frame number.
        "tathum": MappingProxyType(
            {
                "format": "csv",
                "sep": ",",
                "header": None,
                "time_column": 1,
                "time_unit": 1.0 / 250.0,
                "position_columns": [2, 3, 4],
                "length_unit": "mm",
                "missing_sentinel": 0.0,
            }
        ),
        # kinesis reach-to-grasp (shared/data/kinesis_rtg/rtgData.txt): tab-separated with a
        # header, 45 trials in long format; the grip point is the mean of index and thumb tips;
        # occluded frames repeat the last position and are flagged by fingersOccluded.
        "kinesis": MappingProxyType(
            {
                "format": "csv",
                "sep": "\t",
                "header": 0,
                "time_column": "globalTime",
                "time_unit": "ms",
                "trial_column": "trialN",
                "markers": [
                    ["indexXraw", "indexYraw", "indexZraw"],
                    ["thumbXraw", "thumbYraw", "thumbZraw"],
                ],
                "length_unit": "mm",
                "occlusion_columns": ["fingersOccluded"],
                "missing_sentinel": 0.0,
            }
        ),
    }
)
"""Reading options of the two shared datasets, by name (``preset=`` of :func:`read_recordings`)."""


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass(frozen=True)
class Recording:
    """One recorded trial: time stamps and positions, NaN where a sample is missing.

    Attributes
    ----------
    time : ndarray, shape (N,)
        Time stamps, s, strictly increasing (the spacing may be irregular).
    positions : ndarray, shape (N, dims)
        Positions, in ``length_unit`` (metres unless read with a custom scale), NaN where the
        sample is missing (occlusion, sentinel, NaN in the source).
    trial : object
        Trial identifier (file stem, trial number, ...).
    source : str
        File path, or ``"array"`` / ``"dataframe"``.
    length_unit : str
        Unit of ``positions``: ``"m"`` after unit conversion.
    metadata : Mapping
        Read-only extra information (columns used, units read, counts of masked samples ...).
    """

    time: np.ndarray
    positions: np.ndarray
    trial: Any = None
    source: str = ""
    length_unit: str = "m"
    metadata: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self):
        time = np.array(self.time, dtype=np.float64)
        positions = np.array(self.positions, dtype=np.float64)
        if positions.ndim == 1:
            positions = positions[:, None]
        if time.ndim != 1 or positions.ndim != 2 or positions.shape[0] != time.shape[0]:
            raise DataError(
                f"time must be (N,) and positions (N, dims) with the same N, got shapes "
                f"{time.shape} and {positions.shape}",
                "positions",
            )
        time.flags.writeable = False
        positions.flags.writeable = False
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "positions", positions)
        if not isinstance(self.metadata, MappingProxyType):
            object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    def __reduce__(self):
        # picklable for process pools and Dask workers (a mappingproxy is not)
        return (
            _restore_recording,
            (self.time, self.positions, self.trial, self.source, self.length_unit, dict(self.metadata)),
        )

    def __len__(self) -> int:
        return int(self.time.shape[0])

    def to_dataframe(self):
        """The samples as a pandas DataFrame: ``time`` (s) and ``x``, ``y``, ``z`` (m; as many
        as ``dims``), NaN where missing."""
        import pandas as pd

        names = ["x", "y", "z"] if self.dims <= 3 else [f"x{k}" for k in range(self.dims)]
        frame = pd.DataFrame(np.array(self.positions), columns=names[: self.dims])
        frame.insert(0, "time", np.array(self.time))
        return frame

    @property
    def dims(self) -> int:
        """Number of coordinates per sample."""
        return int(self.positions.shape[1])

    @property
    def missing(self) -> np.ndarray:
        """Boolean mask (N,) of missing samples."""
        return np.isnan(self.positions).any(axis=1)

    @property
    def duration(self) -> float:
        """Time from the first to the last sample, s."""
        return float(self.time[-1] - self.time[0]) if len(self) else 0.0

    @property
    def rate(self) -> float:
        """Nominal sampling rate, Hz: one over the median time step."""
        if len(self) < 2:
            return math.nan
        return float(1.0 / np.median(np.diff(self.time)))

    def __repr__(self) -> str:
        return (
            f"Recording(trial={self.trial!r}, samples={len(self)}, dims={self.dims}, "
            f"duration={self.duration:.3f} s, rate={self.rate:.1f} Hz, "
            f"missing={int(self.missing.sum())}, source={self.source!r})"
        )


def _restore_recording(time, positions, trial, source, length_unit, metadata):
    return Recording(time, positions, trial, source, length_unit, metadata)


# --------------------------------------------------------------------------------------------
# units and validation


def _scale(name: str, unit, table: Mapping[str, float]) -> float:
    if isinstance(unit, str):
        try:
            return table[unit]
        except KeyError:
            raise DataError(
                f"{name} must be one of {sorted(table)} or a positive number, got {unit!r}", name
            ) from None
    if isinstance(unit, bool) or not isinstance(unit, (int, float, np.integer, np.floating)):
        raise ArgumentTypeError(
            f"{name} must be one of {sorted(table)} or a positive number, got {_short(unit)}", name
        )
    value = float(unit)
    if not (math.isfinite(value) and value > 0):
        raise DataError(f"{name} must be a positive finite number, got {unit!r}", name)
    return value


def _unit_name(unit) -> str:
    return unit if isinstance(unit, str) else repr(float(unit))


def _checked_time(time: np.ndarray, time_unit, where: str, check_units: bool) -> np.ndarray:
    """Time stamps in s, finite and strictly increasing."""
    scale = _scale("time_unit", time_unit, TIME_UNITS)
    if time.size == 0:
        raise DataError(f"{where}: no samples (empty recording)", "time")
    steps = _validation.increasing_times(time, where=where)
    seconds = time * scale
    if check_units and steps.size:
        median = float(np.median(steps)) * scale
        unit = _unit_name(time_unit)
        if median > MAX_MEDIAN_STEP:
            raise DataError(
                f"{where}: with time_unit={unit!r} the median time step is {median:.4g} s "
                f"(a sampling rate of {1 / median:.3g} Hz): implausible for a recorded movement; "
                f"are the times in ms? Pass time_unit='ms' (or check_units=False)",
                "time_unit",
            )
        if median < MIN_MEDIAN_STEP:
            raise DataError(
                f"{where}: with time_unit={unit!r} the median time step is {median:.4g} s "
                f"(a sampling rate of {1 / median:.3g} Hz): implausible for a recorded movement; "
                f"are the times in s? Pass time_unit='s' (or check_units=False)",
                "time_unit",
            )
        largest = float(steps.max()) * scale
        if largest > 1000.0 * median and largest > 1.0:
            warnings.warn(
                f"{where}: the largest time step ({largest:.4g} s) is more than 1000 times the "
                f"median step ({median:.4g} s): mixed time units or a pause in the recording?",
                UserWarning,
                stacklevel=3,
            )
    return seconds


def _checked_positions(positions, length_unit, where: str, check_units: bool) -> np.ndarray:
    scale = _scale("length_unit", length_unit, LENGTH_UNITS)
    if np.isinf(positions).any():
        index = int(np.flatnonzero(np.isinf(positions).any(axis=1))[0])
        raise DataError(
            f"{where}: positions must be finite or NaN (missing), got inf at sample {index}",
            "positions",
        )
    metres = positions * scale
    if check_units and np.isfinite(metres).any():
        span = float(np.nanmax(np.nanmax(metres, axis=0) - np.nanmin(metres, axis=0)))
        if span > MAX_SPAN:
            unit = _unit_name(length_unit)
            raise DataError(
                f"{where}: with length_unit={unit!r} the positions span {span:.4g} m: implausible "
                f"for a reaching movement; are they in mm? Pass length_unit='mm' (or "
                f"check_units=False)",
                "length_unit",
            )
    return metres


def _missing_mask(coordinates: list[np.ndarray], sentinel, occluded) -> np.ndarray:
    """Missing samples (N,) from per-marker coordinate blocks (N, k), a sentinel, flags."""
    mask = np.zeros(coordinates[0].shape[0], dtype=bool)
    for block in coordinates:
        mask |= np.isnan(block).any(axis=1)
        if sentinel is not None and block.shape[1] >= 2:
            mask |= (block == sentinel).all(axis=1)
    if occluded is not None:
        mask |= occluded
    return mask


def _build(
    time,
    coordinates: list[np.ndarray],
    *,
    time_unit,
    length_unit,
    missing_sentinel,
    occluded,
    trial,
    source: str,
    check_units: bool,
    metadata: dict,
) -> Recording:
    same = trial is None or str(trial) == Path(source).stem
    where = source if same else f"{source} (trial {trial!r})"
    time = np.asarray(time, dtype=np.float64)
    if time.size == 0:
        raise DataError(f"{where}: no samples (empty recording)", "time")
    _scale("time_unit", time_unit, TIME_UNITS)
    _scale("length_unit", length_unit, LENGTH_UNITS)
    if missing_sentinel is not None:
        if isinstance(missing_sentinel, bool) or not isinstance(
            missing_sentinel, (int, float, np.integer, np.floating)
        ):
            raise ArgumentTypeError(
                f"missing_sentinel must be a number or None, got {_short(missing_sentinel)}",
                "missing_sentinel",
            )
        missing_sentinel = float(missing_sentinel)
    missing = _missing_mask(coordinates, missing_sentinel, occluded)
    stacked = np.stack(coordinates, axis=0)  # (markers, N, k)
    positions = stacked.mean(axis=0)
    positions[missing] = np.nan
    seconds = _checked_time(time, time_unit, where, check_units)
    metres = _checked_positions(positions, length_unit, where, check_units)
    if missing.all():
        raise DataError(
            f"{where}: all {missing.size} samples are missing (NaN, sentinel "
            f"{missing_sentinel!r} or occlusion flags)",
            "positions",
        )
    info = dict(metadata)
    info.update(
        {
            "time_unit": time_unit,
            "source_length_unit": length_unit,
            "missing_samples": int(missing.sum()),
            "markers": len(coordinates),
        }
    )
    return Recording(
        time=seconds,
        positions=metres,
        trial=trial,
        source=source,
        length_unit="m",
        metadata=info,
    )


def _as_float(name: str, values, where: str) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise DataError(f"{where}: {name} must hold numbers, got {_short(values)}", name) from None
    return array


# --------------------------------------------------------------------------------------------
# arrays


def recording_from_arrays(
    time,
    positions,
    *,
    time_unit="s",
    length_unit="m",
    trial=None,
    missing_sentinel=None,
    occluded=None,
    source: str = "array",
    check_units: bool = True,
    metadata: Mapping[str, Any] | None = None,
) -> Recording:
    """A :class:`Recording` from NumPy arrays.

    Parameters
    ----------
    time : array_like, shape (N,)
        Time stamps in ``time_unit``, strictly increasing.
    positions : array_like, shape (N,), (N, dims) or (markers, N, dims)
        Coordinates in ``length_unit``; NaN marks a missing sample. A 3-D array holds several
        markers, combined by their mean (a sample is missing if any marker is).
    time_unit : {"s", "ms", "us"} or float
        Unit of ``time`` (a number: seconds per unit).
    length_unit : {"m", "cm", "mm"} or float
        Unit of ``positions`` (a number: metres per unit); the result is in metres.
    trial : object, optional
        Trial identifier.
    missing_sentinel : float, optional
        A value that codes a missing sample when every coordinate (of a marker with at least
        two coordinates) equals it, e.g. ``0.0`` for Optotrak; None (default) disables.
    occluded : array_like of bool, shape (N,), optional
        True where a sample is flagged as occluded (masked to NaN).
    check_units : bool
        Raise :class:`DataError` on implausible units (see module docstring).
    """
    where = source
    time_array = _as_float("time", time, where)
    if time_array.ndim != 1:
        raise DataError(f"{where}: time must be 1-D (N,), got shape {time_array.shape}", "time")
    array = _as_float("positions", positions, where)
    n = time_array.shape[0]
    if array.ndim == 1:
        array = array[:, None]
    if array.ndim == 2:
        blocks = [array]
    elif array.ndim == 3:
        blocks = list(array)
    else:
        raise DataError(
            f"{where}: positions must have shape (N,), (N, dims) or (markers, N, dims), got "
            f"{array.shape}",
            "positions",
        )
    if blocks[0].shape[0] != n:
        raise DataError(
            f"{where}: positions must have one row per time stamp ({n}), got shape {array.shape}",
            "positions",
        )
    flags = None
    if occluded is not None:
        flags = np.asarray(occluded)
        if flags.shape != (n,):
            raise DataError(
                f"{where}: occluded must have shape ({n},), got {flags.shape}", "occluded"
            )
        flags = flags.astype(bool)
    return _build(
        time_array,
        blocks,
        time_unit=time_unit,
        length_unit=length_unit,
        missing_sentinel=missing_sentinel,
        occluded=flags,
        trial=trial,
        source=source,
        check_units=check_units,
        metadata=dict(metadata or {}),
    )


# --------------------------------------------------------------------------------------------
# DataFrames

_TIME_NAMES = ("time", "t", "time_s", "times", "timestamp", "seconds")
_AXIS_NAMES = (("x",), ("x", "y"), ("x", "y", "z"))


def _column(frame, spec, where: str, role: str):
    """Resolve a column given by name or by 0-based number."""
    columns = list(frame.columns)
    if spec in columns:
        return spec
    if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        if 0 <= spec < len(columns):
            return columns[spec]
        raise DataError(
            f"{where}: {role} column number {spec} is out of range: the table has "
            f"{len(columns)} columns (0 to {len(columns) - 1})",
            role,
        )
    shown = ", ".join(repr(c) for c in columns[:30]) + (" ..." if len(columns) > 30 else "")
    raise DataError(f"{where}: {role} column {spec!r} not found; columns are: {shown}", role)


def _guess_time(frame, where: str):
    lowered = {str(c).lower(): c for c in frame.columns}
    for name in _TIME_NAMES:
        if name in lowered:
            return lowered[name]
    return frame.columns[0]


def _guess_positions(frame, used, where: str):
    lowered = {str(c).lower(): c for c in frame.columns}
    for axes in reversed(_AXIS_NAMES):
        if all(a in lowered for a in axes):
            return [lowered[a] for a in axes]
    rest = [c for c in frame.columns if c not in used and frame[c].dtype.kind in "iuf"]
    if 1 <= len(rest) <= 3:
        return rest
    raise DataError(
        f"{where}: cannot tell the position columns among {[str(c) for c in rest]}; pass "
        f"position_columns=[...] or markers=[[...], [...]] (or preset='tathum' / 'kinesis' "
        f"for the shared datasets)",
        "position_columns",
    )


def _numeric(frame, column, where: str, role: str) -> np.ndarray:
    import pandas as pd

    series = frame[column]
    if series.dtype.kind in "iufb":
        return series.to_numpy(dtype=np.float64)
    converted = pd.to_numeric(series, errors="coerce")
    bad = converted.isna() & series.notna()
    if bad.any():
        first = series[bad].iloc[0]
        raise DataError(
            f"{where}: {role} column {column!r} must hold numbers, got {first!r} in "
            f"{int(bad.sum())} rows",
            role,
        )
    return converted.to_numpy(dtype=np.float64)


def _marker_spec(position_columns, markers) -> list[list]:
    if markers is not None and position_columns is not None:
        raise DataError(
            "give either position_columns or markers, not both", "markers"
        )
    if markers is not None:
        if isinstance(markers, (str, bytes)) or not isinstance(markers, Sequence) or not markers:
            raise DataError(
                f"markers must be a non-empty list of column lists, got {_short(markers)}",
                "markers",
            )
        spec = []
        for marker in markers:
            if isinstance(marker, (str, int, np.integer)):
                marker = [marker]
            spec.append(list(marker))
        if len({len(m) for m in spec}) != 1:
            raise DataError(
                f"every marker must have the same number of coordinates, got {_short(markers)}",
                "markers",
            )
        return spec
    if position_columns is None:
        return None
    if isinstance(position_columns, (str, int, np.integer)):
        position_columns = [position_columns]
    columns = list(position_columns)
    if not 1 <= len(columns) <= 3:
        raise DataError(
            f"position_columns must name 1 to 3 columns, got {_short(position_columns)}",
            "position_columns",
        )
    return [columns]


def _frame_recordings(
    frame,
    *,
    trial_column,
    time_column,
    position_columns,
    markers,
    occlusion_columns,
    time_unit,
    length_unit,
    missing_sentinel,
    check_units,
    source: str,
    trial=None,
    skip_bad_trials: bool = False,
    errors: list | None = None,
) -> list[Recording]:
    where = source
    if frame.shape[0] == 0:
        raise DataError(f"{where}: no samples (empty table)", "frame")
    spec = _marker_spec(position_columns, markers)
    time_name = (
        _guess_time(frame, where) if time_column is None else _column(frame, time_column, where, "time")
    )
    trial_name = None
    if trial_column is not None:
        trial_name = _column(frame, trial_column, where, "trial")
    used = {time_name, trial_name}
    if spec is None:
        spec = [_guess_positions(frame, used, where)]
    marker_names = [[_column(frame, c, where, "position") for c in m] for m in spec]
    flag_names = []
    if occlusion_columns is not None:
        if isinstance(occlusion_columns, (str, int, np.integer)):
            occlusion_columns = [occlusion_columns]
        flag_names = [_column(frame, c, where, "occlusion") for c in occlusion_columns]

    time_all = _numeric(frame, time_name, where, "time")
    blocks_all = [
        np.column_stack([_numeric(frame, c, where, "position") for c in m]) for m in marker_names
    ]
    flags_all = None
    if flag_names:
        flags_all = np.zeros(frame.shape[0], dtype=bool)
        for c in flag_names:
            values = _numeric(frame, c, where, "occlusion")
            flags_all |= np.nan_to_num(values, nan=1.0) != 0
    metadata = {
        "time_column": str(time_name),
        "position_columns": [[str(c) for c in m] for m in marker_names],
        "occlusion_columns": [str(c) for c in flag_names],
    }

    if trial_name is None:
        groups = [(trial, np.arange(frame.shape[0]))]
    else:
        import pandas as pd

        codes, uniques = pd.factorize(frame[trial_name])  # in order of appearance
        if (codes < 0).any():
            raise DataError(
                f"{where}: trial column {trial_name!r} is empty in {int((codes < 0).sum())} rows "
                f"(first at row {int(np.flatnonzero(codes < 0)[0])})",
                "trial",
            )
        order = np.argsort(codes, kind="stable")
        bounds = np.searchsorted(codes[order], np.arange(len(uniques) + 1))
        groups = [
            (_plain(key), order[bounds[k] : bounds[k + 1]]) for k, key in enumerate(uniques)
        ]

    recordings = []
    for key, rows in groups:
        try:
            recordings.append(
                _build(
                    time_all[rows],
                    [b[rows] for b in blocks_all],
                    time_unit=time_unit,
                    length_unit=length_unit,
                    missing_sentinel=missing_sentinel,
                    occluded=None if flags_all is None else flags_all[rows],
                    trial=key,
                    source=source,
                    check_units=check_units,
                    metadata=metadata,
                )
            )
        except DataError as error:
            if not skip_bad_trials:
                raise
            if errors is not None:
                errors.append((source, key, str(error)))
    return recordings


def _plain(key):
    return key.item() if isinstance(key, np.generic) else key


def recordings_from_dataframe(
    frame,
    *,
    trial_column="trial",
    time_column="time",
    position_columns=None,
    markers=None,
    occlusion_columns=None,
    time_unit="s",
    length_unit="m",
    missing_sentinel=None,
    check_units: bool = True,
    source: str = "dataframe",
) -> list[Recording]:
    """Recordings from a pandas DataFrame in long format (one row per sample).

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per sample, trials stacked.
    trial_column : str or int or None
        Column holding the trial identifier (default ``"trial"``); None for a single trial.
        Trials come out in order of first appearance.
    time_column : str or int or None
        Column of time stamps (default ``"time"``); None guesses (a column named time, t,
        time_s, ... else the first column).
    position_columns : list of str or int, optional
        One to three coordinate columns. Default: columns named x, y, z if present, else the
        remaining 1 to 3 numeric columns.
    markers : list of lists, optional
        Several markers combined by their mean, e.g. ``[["indexX", "indexY", "indexZ"],
        ["thumbX", "thumbY", "thumbZ"]]`` for the grip point. A sample is missing if any marker
        is. Exclusive with ``position_columns``.
    occlusion_columns : str or list, optional
        Columns flagging occluded samples (nonzero or True means occluded).
    time_unit, length_unit, missing_sentinel, check_units
        As in :func:`recording_from_arrays`.

    Returns
    -------
    list of Recording

    Raises
    ------
    DataError
        Missing columns (the message lists the available ones), non-numeric values, empty or
        all-missing trials, time not increasing within a trial, implausible units.
    """
    import pandas as pd

    if not isinstance(frame, pd.DataFrame):
        raise ArgumentTypeError(
            f"frame must be a pandas DataFrame, got {type(frame).__name__}", "frame"
        )
    if trial_column is not None and trial_column not in frame.columns and trial_column == "trial":
        trial_column = None  # the default is optional: a frame without it is one trial
    return _frame_recordings(
        frame,
        trial_column=trial_column,
        time_column=time_column,
        position_columns=position_columns,
        markers=markers,
        occlusion_columns=occlusion_columns,
        time_unit=time_unit,
        length_unit=length_unit,
        missing_sentinel=missing_sentinel,
        check_units=check_units,
        source=source,
    )


# --------------------------------------------------------------------------------------------
# files


def _first_line(path: Path) -> str:
    with open(path, "r", encoding="utf-8", errors="replace") as handle:
        for line in handle:
            if line.strip():
                return line.rstrip("\r\n")
    return ""


def _detect_sep(line: str) -> str:
    for candidate in ("\t", ",", ";"):
        if candidate in line:
            return candidate
    return r"\s+"


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _detect_header(line: str, sep: str) -> int | None:
    fields = re.split(sep, line.strip()) if sep == r"\s+" else line.split(sep)
    fields = [f.strip().strip('"').strip("'") for f in fields]
    return None if all(_is_number(f) or f == "" for f in fields) else 0


def _read_table(path: Path, sep, header):
    import pandas as pd

    where = str(path)
    line = _first_line(path)
    if not line:
        raise DataError(f"{where}: the file is empty", "paths")
    if sep is None:
        sep = _detect_sep(line)
    if header == "auto":
        header = _detect_header(line, sep)
    try:
        frame = pd.read_csv(path, sep=sep, header=header, engine="c" if len(sep) == 1 else "python")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as error:
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise DataError(f"{where}: cannot parse as a table (sep={sep!r}): {first}", "paths") from None
    if frame.shape[0] == 0:
        raise DataError(f"{where}: the file has a header but no samples", "paths")
    return frame


def _read_c3d(path: Path, *, markers, position_columns, length_unit, check_units, trial):
    try:
        import ezc3d
    except ImportError:
        raise DataError(
            "reading C3D files needs the optional dependency ezc3d: pip install reachplan[c3d]",
            "format",
        ) from None
    where = str(path)
    try:
        c3d = ezc3d.c3d(str(path))
    except Exception as error:  # ezc3d raises plain RuntimeError / IOError
        raise DataError(f"{where}: cannot read as C3D: {error}", "paths") from None
    parameters = c3d["parameters"]["POINT"]
    labels = [str(label).strip() for label in parameters["LABELS"]["value"]]
    rate = float(np.ravel(parameters["RATE"]["value"])[0])
    points = np.asarray(c3d["data"]["points"], dtype=np.float64)  # (4, markers, frames)
    if points.ndim != 3 or points.shape[2] == 0 or not labels:
        raise DataError(f"{where}: the C3D file holds no marker samples", "paths")
    unit = length_unit
    if unit is None:
        units = parameters.get("UNITS", {}).get("value", ["mm"])
        unit = str(units[0]).strip() if len(units) else "mm"
        if unit not in LENGTH_UNITS:
            raise DataError(
                f"{where}: POINT:UNITS is {unit!r}; pass length_unit= explicitly", "length_unit"
            )
    residuals = c3d["data"].get("meta_points", {}).get("residuals") if "meta_points" in c3d["data"] else None
    if markers is None:
        if position_columns is None:
            if len(labels) != 1:
                raise DataError(
                    f"{where}: the file has {len(labels)} markers {labels[:20]}; pass markers=[...] "
                    f"(labels, combined by their mean)",
                    "markers",
                )
            markers = [labels[0]]
        else:
            markers = position_columns if isinstance(position_columns, (list, tuple)) else [position_columns]
    if isinstance(markers, str):
        markers = [markers]
    blocks = []
    for marker in markers:
        if isinstance(marker, (list, tuple)):
            if len(marker) != 1:
                raise DataError(
                    f"{where}: C3D markers are given by label, one per marker, got {marker!r}",
                    "markers",
                )
            marker = marker[0]
        if isinstance(marker, (int, np.integer)) and not isinstance(marker, bool):
            if not 0 <= marker < len(labels):
                raise DataError(
                    f"{where}: marker number {marker} is out of range (0 to {len(labels) - 1})",
                    "markers",
                )
            index = int(marker)
        elif marker in labels:
            index = labels.index(marker)
        else:
            raise DataError(f"{where}: marker {marker!r} not found; labels are: {labels}", "markers")
        block = points[:3, index, :].T.copy()
        if residuals is not None:
            block[np.asarray(residuals)[0, index, :] < 0] = np.nan
        blocks.append(block)
    frames = points.shape[2]
    time = np.arange(frames, dtype=np.float64) / rate
    return _build(
        time,
        blocks,
        time_unit="s",
        length_unit=unit,
        missing_sentinel=0.0,
        occluded=None,
        trial=trial,
        source=where,
        check_units=check_units,
        metadata={"rate": rate, "markers_used": [str(m) for m in markers], "labels": labels},
    )


def _trial_from_stem(stem: str):
    match = re.search(r"trial_?(\d+)$", stem)
    return int(match.group(1)) if match else stem


def read_recordings(
    paths,
    *,
    format=None,
    preset=None,
    sep=None,
    header="auto",
    time_column=None,
    position_columns=None,
    markers=None,
    trial_column=None,
    occlusion_columns=None,
    time_unit=None,
    length_unit=None,
    missing_sentinel=0.0,
    check_units: bool = True,
    skip_bad_trials: bool = False,
    errors: list | None = None,
) -> list[Recording]:
    """Read recordings from CSV/TSV/text or C3D files.

    Parameters
    ----------
    paths : str, Path, or a sequence of them
        Files to read; a directory reads every ``*.csv``, ``*.tsv``, ``*.txt`` and ``*.c3d``
        file in it (sorted, not recursive).
    format : {"csv", "c3d"}, optional
        File format; default from the suffix (``.c3d`` is C3D, anything else a delimited table).
    preset : {"tathum", "kinesis"}, optional
        Options of a known dataset (see :data:`PRESETS`); explicit arguments override them.
    sep : str, optional
        Column separator; default detected from the first line (tab, comma, semicolon, else
        white space). Parsing is done by :func:`pandas.read_csv`.
    header : "auto", int or None
        Row number of the header, None for none; "auto" (default) takes the first line as a
        header if any field of it is not a number.
    time_column : str or int, optional
        Column of time stamps, by name or 0-based number. Default: a column named time, t,
        time_s, ... else the first column.
    position_columns : list of str or int, optional
        One to three coordinate columns (default: x, y, z if named so, else the remaining 1-3
        numeric columns).
    markers : list of lists, optional
        Several markers combined by their mean (e.g. the grip point of index and thumb). For
        C3D, a list of marker labels.
    trial_column : str or int, optional
        Column of trial identifiers for long-format files holding several trials.
    occlusion_columns : str or list, optional
        Columns flagging occluded samples (nonzero means occluded, masked to NaN); ``[]``
        turns a preset's flags off.
    time_unit : {"s", "ms", "us"} or float
        Unit of the time column (None: the preset's, else "s"); a number is seconds per unit
        (``1/250`` turns frame numbers at 250 Hz into seconds).
    length_unit : {"m", "cm", "mm"} or float
        Unit of the coordinates (None: the preset's, else "m"; for C3D from POINT:UNITS); the
        recordings are in metres.
    missing_sentinel : float or None
        Coordinate value coding a missing sample when all coordinates of a marker (with at
        least two coordinates) equal it; default 0.0 (``0, 0, 0`` is the Optotrak and Vicon
        occlusion code). A single coordinate equal to it is a legitimate value. None disables.

    Column and unit options left at None take the preset's value (or the default), so callers
    may pass None for everything they do not set.
    check_units : bool
        Raise on implausible time or length units (median time step > 1 s or < 10 us,
        coordinates spanning > 10 m); default True.
    skip_bad_trials : bool
        If True, files and trials that cannot be used (empty, all missing, ...) are skipped
        instead of raising; their ``(source, trial, reason)`` is appended to ``errors`` if given.
    errors : list, optional
        Receives the reasons of skipped files/trials when ``skip_bad_trials`` is True.

    Returns
    -------
    list of Recording
        One per file, or one per trial for long-format files (``trial_column``). The trial
        identifier is the trial column value, else the file stem (its trailing number for the
        "tathum" preset).

    Raises
    ------
    DataError
        Empty files, unknown columns (the message lists the available ones), non-numeric
        cells, all-missing trials, time stamps not increasing, implausible units.
    """
    options: dict[str, Any] = {
        "time_column": None,
        "position_columns": None,
        "markers": None,
        "trial_column": None,
        "occlusion_columns": None,
        "time_unit": "s",
        "length_unit": "m",
        "missing_sentinel": 0.0,
    }
    if preset is not None:
        if preset not in PRESETS:
            raise DataError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}", "preset")
        chosen = dict(PRESETS[preset])
        chosen_format, chosen_sep = chosen.pop("format"), chosen.pop("sep")
        format = chosen_format if format is None else format
        sep = chosen_sep if sep is None else sep
        chosen_header = chosen.pop("header")
        header = chosen_header if header == "auto" else header
        options.update(chosen)
    given = {
        "time_column": time_column,
        "position_columns": position_columns,
        "markers": markers,
        "trial_column": trial_column,
        "occlusion_columns": occlusion_columns,
        "time_unit": time_unit,
        "length_unit": length_unit,
        "missing_sentinel": missing_sentinel,
    }
    # None means "not given" (the preset's or the default value), so that callers such as a
    # CLI can pass None for every option they did not set; missing_sentinel=None, however,
    # turns the sentinel off, and occlusion_columns=[] turns a preset's flags off.
    for key, value in given.items():
        if value is None and key != "missing_sentinel":
            continue
        options[key] = value
    explicit_columns = given["position_columns"] is not None
    explicit_markers = given["markers"] is not None
    if explicit_columns and not explicit_markers:
        options["markers"] = None  # explicit position_columns override a preset's markers
    if explicit_markers and not explicit_columns:
        options["position_columns"] = None  # and explicit markers a preset's position_columns
    if options["occlusion_columns"] is not None and len(options["occlusion_columns"]) == 0:
        options["occlusion_columns"] = None

    files = _expand(paths)
    recordings: list[Recording] = []
    for path in files:
        kind = format or ("c3d" if path.suffix.lower() == ".c3d" else "csv")
        try:
            if kind == "c3d":
                recordings.append(
                    _read_c3d(
                        path,
                        markers=options["markers"],
                        position_columns=options["position_columns"],
                        length_unit=(
                            None if length_unit is None else options["length_unit"]
                        ),
                        check_units=check_units,
                        trial=path.stem,
                    )
                )
                continue
            if kind != "csv":
                raise DataError(f"format must be 'csv' or 'c3d', got {kind!r}", "format")
            frame = _read_table(path, sep, header)
            trial = _trial_from_stem(path.stem) if preset == "tathum" else path.stem
            recordings.extend(
                _frame_recordings(
                    frame,
                    trial_column=options["trial_column"],
                    time_column=options["time_column"],
                    position_columns=options["position_columns"],
                    markers=options["markers"],
                    occlusion_columns=options["occlusion_columns"],
                    time_unit=options["time_unit"],
                    length_unit=options["length_unit"],
                    missing_sentinel=options["missing_sentinel"],
                    check_units=check_units,
                    source=str(path),
                    trial=trial,
                    skip_bad_trials=skip_bad_trials,
                    errors=errors,
                )
            )
        except DataError as error:
            if not skip_bad_trials:
                raise
            if errors is not None:
                stem = _trial_from_stem(path.stem) if preset == "tathum" else path.stem
                errors.append((str(path), stem, str(error)))
    return recordings


def _natural(path: Path):
    """Sort key putting trial_2 before trial_10."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name)]


def _expand(paths) -> list[Path]:
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    if isinstance(paths, (bytes,)) or not isinstance(paths, Sequence) and not hasattr(paths, "__iter__"):
        raise ArgumentTypeError(
            f"paths must be a path or a sequence of paths, got {_short(paths)}", "paths"
        )
    files: list[Path] = []
    for entry in paths:
        if not isinstance(entry, (str, os.PathLike)):
            raise ArgumentTypeError(f"paths must hold file paths, got {_short(entry)}", "paths")
        path = Path(entry)
        if path.is_dir():
            found = sorted(
                (p for p in path.iterdir()
                if p.is_file() and p.suffix.lower() in (".csv", ".tsv", ".txt", ".c3d")),
                key=_natural,
            )
            if not found:
                raise DataError(f"{path}: the folder holds no .csv/.tsv/.txt/.c3d files", "paths")
            files.extend(found)
        elif path.is_file():
            files.append(path)
        else:
            raise DataError(f"{path}: no such file or folder", "paths")
    if not files:
        raise DataError("paths must name at least one file, got an empty list", "paths")
    return files
