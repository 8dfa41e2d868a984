"""Checks of Python-level arguments (data I/O, preprocessing, fitting options).

The planners' arguments are checked by the Rust core; these are the checks of arguments that
only the Python layer sees. Each returns the canonical form of its argument or raises an
exception of :mod:`reachplan.exceptions` naming the argument, the requirement and the value.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .exceptions import ArgumentTypeError, DataError, InvalidArgumentError

_REAL_TYPES = (int, float)


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _reject_boundary_entry(name: str, value) -> None:
    """``natural`` / ``weighted(...)`` where a plain value is required: a ValueError."""
    from . import _core

    if isinstance(value, (_core.Natural, _core.Weighted, _core.WeightedState)):
        raise InvalidArgumentError(
            f"{name} must be a number here, got {value!r}: natural and weighted boundary "
            f"conditions are accepted only by the boundary entries of minimum_effort "
            f"(start, end, initial, final) with an integer order", name)


def real(name: str, value) -> float:
    """A real number (not bool, not complex) as a float; NaN and inf pass through."""
    kind = type(value)
    if kind is float:
        return value
    if kind is int:
        try:
            return float(value)
        except OverflowError:   # beyond the float range: infinite, for the finiteness checks
            return math.inf if value > 0 else -math.inf
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        _reject_boundary_entry(name, value)
        if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
            return float(value)
        raise ArgumentTypeError(
            f"{name} must be a real number, got {_short(value)} of type {kind.__name__}", name
        )
    return float(value)


def finite(name: str, value) -> float:
    """A finite real number."""
    number = real(name, value)
    if not math.isfinite(number):
        raise InvalidArgumentError(f"{name} must be finite, got {number!r}", name)
    return number


def positive(name: str, value) -> float:
    """A finite real number > 0."""
    number = real(name, value)
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidArgumentError(f"{name} must be positive and finite, got {number!r}", name)
    return number


def integer(name: str, value, *, minimum: int | None = None) -> int:
    """An integer (Python or NumPy; not bool, not a float)."""
    if type(value) is int:
        number = value
    elif isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ArgumentTypeError(
            f"{name} must be an integer, got {_short(value)} of type {type(value).__name__}", name
        )
    else:
        number = int(value)
    if minimum is not None and number < minimum:
        raise InvalidArgumentError(f"{name} must be an integer >= {minimum}, got {number}", name)
    return number


def position(name: str, value) -> tuple[list[float], bool]:
    """A position: a real scalar (1-D movement) or a 1-D sequence with one entry per axis.

    Returns ``(values, is_scalar)``; every value is finite.
    """
    kind = type(value)
    if kind is float or kind is int:
        number = real(name, value)
        if not math.isfinite(number):
            raise InvalidArgumentError(f"{name} must be finite, got {number!r}", name)
        return [number], True
    _reject_boundary_entry(name, value)
    if isinstance(value, str) or value is None:
        raise ArgumentTypeError(
            f"{name} must be a real number or a sequence of real numbers, got {_short(value)}",
            name,
        )
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
        return [finite(name, value)], True
    try:
        array = np.asarray(value)
    except Exception as error:  # ragged nested sequences and the like
        raise ArgumentTypeError(
            f"{name} must be a real number or a 1-D sequence of real numbers, got {_short(value)}",
            name,
        ) from error
    if array.dtype.kind not in "iuf" or array.dtype == np.bool_:
        raise ArgumentTypeError(
            f"{name} must hold real numbers, got {_short(value)} (dtype {array.dtype})", name
        )
    if array.ndim == 0:
        return [finite(name, array)], True
    if array.ndim != 1 or array.size == 0:
        raise InvalidArgumentError(
            f"{name} must be a scalar or a non-empty 1-D vector, got shape {array.shape}", name
        )
    values = array.astype(float)
    if not np.all(np.isfinite(values)):
        raise InvalidArgumentError(f"{name} must be finite, got {_short(values.tolist())}", name)
    return values.tolist(), False


def increasing_times(time: np.ndarray, *, where: str = "") -> np.ndarray:
    """Check that recorded time stamps are finite and strictly increasing (DataError naming
    the first offending sample, prefixed by ``where``); returns ``np.diff(time)``."""
    prefix = f"{where}: " if where else ""
    bad = ~np.isfinite(time)
    if bad.any():
        index = int(np.flatnonzero(bad)[0])
        raise DataError(
            f"{prefix}time must be finite, got {float(time[index])!r} at sample {index} "
            f"({int(bad.sum())} non-finite time stamps)",
            "time",
        )
    steps = np.diff(time)
    if (steps <= 0).any():
        index = int(np.flatnonzero(steps <= 0)[0])
        raise DataError(
            f"{prefix}time stamps must be strictly increasing, got {float(time[index])!r} then "
            f"{float(time[index + 1])!r} at samples {index} and {index + 1}",
            "time",
        )
    return steps
