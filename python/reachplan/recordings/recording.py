"""The :class:`Recording` value class and the array check every reader shares."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping

import numpy as np

from .._validation import _short
from ..exceptions import ArgumentTypeError, DataError

__all__ = ["Recording", "float_array", "checked_flag", "checked_sentinel"]


def float_array(name: str, values, where: str = "") -> np.ndarray:
    """``values`` as a float64 array (any shape), refusing what is not numbers.

    Strings, booleans, ``None`` and other objects are an :class:`ArgumentTypeError` naming
    ``name`` (prefixed by ``where``), not silently converted: missing samples are NaN.
    """
    prefix = f"{where}: " if where else ""
    if isinstance(values, (str, bytes)) or values is None:
        raise ArgumentTypeError(
            f"{prefix}{name} must be an array of real numbers, got {_short(values)}", name)
    try:
        array = np.asarray(values)
    except (TypeError, ValueError):  # ragged nested sequences and the like
        raise ArgumentTypeError(
            f"{prefix}{name} must be an array of real numbers, got {_short(values)}", name
        ) from None
    if array.dtype.kind not in "iuf":
        raise ArgumentTypeError(
            f"{prefix}{name} must hold real numbers (NaN for a missing sample), got dtype "
            f"{array.dtype}: {_short(values)}",
            name,
        )
    return array.astype(np.float64, copy=False)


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
        time = np.array(float_array("time", self.time))
        positions = np.array(float_array("positions", self.positions))
        if not isinstance(self.source, str):
            raise ArgumentTypeError(
                f"source must be a str, got {_short(self.source)}", "source")
        if not isinstance(self.length_unit, str):
            raise ArgumentTypeError(
                f"length_unit must be a str, got {_short(self.length_unit)}", "length_unit")
        if not isinstance(self.metadata, Mapping):
            raise ArgumentTypeError(
                f"metadata must be a mapping, got {_short(self.metadata)}", "metadata")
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



def checked_flag(name: str, value) -> bool:
    """A boolean option (``True``/``False``, NumPy bools too); anything else, e.g. the string
    ``"no"``, is an :class:`ArgumentTypeError` rather than a truth value."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ArgumentTypeError(f"{name} must be True or False, got {_short(value)}", name)


def checked_sentinel(value) -> float | None:
    """``missing_sentinel``: a real number (as a float) or None."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise ArgumentTypeError(
            f"missing_sentinel must be a real number or None, got {_short(value)}",
            "missing_sentinel")
    return float(value)
