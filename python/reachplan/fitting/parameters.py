"""The parameters of a fit: their domains, and the checks of ``fixed``, ``bounds`` and
``initial`` (each value is checked up front, so that a bad one is an error naming it, not a
nonsense fit).

Every model has the timing parameters ``start_time`` (s), ``duration`` (s, > 0) and
``amplitude`` (path length, m, > 0), its shape parameters (``order`` in [1, MAX_ORDER],
``a`` and ``b`` >= 1, ``normalized_weight`` >= 0; the minimum-time ``order`` is an integer),
and the positions ``start`` and ``end`` (fitted by linear least squares; they can be fixed,
but take no bounds or starting values). Unless ``duration`` is fixed or bounded the optimizer
varies ``end_time`` instead of ``duration``, and ``bounds`` may then bound ``end_time``.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from .. import _validation
from ..exceptions import ArgumentTypeError, InvalidArgumentError
from .models import SpeedModel, parameter_names

__all__ = ["POSITION_NAMES", "check_fixed", "check_bounds", "check_initial", "domain_of"]

POSITION_NAMES = ("start", "end")

# (low, high, low is open): the values a timing parameter may take
_TIMING_DOMAINS = {
    "start_time": (-math.inf, math.inf, False),
    "end_time": (-math.inf, math.inf, False),
    "duration": (0.0, math.inf, True),
    "amplitude": (0.0, math.inf, True),
}


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def domain_of(model: SpeedModel, name: str) -> Tuple[float, float, bool]:
    """(low, high, low is open) of a speed-model parameter of ``model``."""
    if name in _TIMING_DOMAINS:
        return _TIMING_DOMAINS[name]
    low, high = model.shape_domain()[name]
    return low, high, False


def _describe(low: float, high: float, open_low: bool, integer: bool) -> str:
    kind = "an integer" if integer else "a finite real number"
    if math.isinf(low) and math.isinf(high):
        return kind
    if math.isinf(high):
        return f"{kind} {'>' if open_low else '>='} {low:g}"
    return f"{kind} from {low:g} to {high:g}"


def _check_mapping(kind: str, mapping) -> Dict[str, Any]:
    if mapping is None:
        return {}
    if not isinstance(mapping, Mapping):
        raise ArgumentTypeError(f"{kind} must be a mapping of parameter names to values, got "
                                f"{_short(mapping)} of type {type(mapping).__name__}", kind)
    for key in mapping:
        if not isinstance(key, str):
            raise ArgumentTypeError(f"{kind} keys must be parameter names (str), got "
                                    f"{key!r} of type {type(key).__name__}", kind)
    return dict(mapping)


def _check_names(kind: str, mapping: Dict[str, Any], allowed, model: SpeedModel) -> None:
    for name in mapping:
        if name not in allowed:
            raise InvalidArgumentError(
                f"{kind} has unknown parameter {name!r}; model {model.name!r} takes "
                f"{', '.join(allowed)}", kind)


def _check_value(label: str, value, model: SpeedModel, name: str) -> float:
    """A parameter value inside its domain, as a float (int for discrete parameters)."""
    low, high, open_low = domain_of(model, name)
    integer = name in model.discrete
    if integer:
        number = _validation.integer(label, value)
    else:
        number = _validation.real(label, value)
    inside = math.isfinite(number) and (number > low if open_low else number >= low) \
        and number <= high
    if not inside:
        raise InvalidArgumentError(
            f"{label} must be {_describe(low, high, open_low, integer)}, got {number!r}", label)
    return number


def _check_position(label: str, value):
    """A fixed position: a finite number or a 1-D sequence of finite numbers (one per axis),
    as a float or a tuple of floats."""
    values, scalar = _validation.position(label, value)
    return values[0] if scalar else tuple(values)


def check_fixed(model: SpeedModel, fixed) -> Dict[str, Any]:
    """``fixed`` as {name: value}, each value checked against its parameter's domain."""
    mapping = _check_mapping("fixed", fixed)
    _check_names("fixed", mapping, parameter_names(model) + POSITION_NAMES, model)
    out = {}
    for name, value in mapping.items():
        label = f"fixed[{name!r}]"
        out[name] = _check_position(label, value) if name in POSITION_NAMES \
            else _check_value(label, value, model, name)
    return out


def check_initial(model: SpeedModel, initial) -> Dict[str, float]:
    """``initial`` as {name: value} (starting values of the speed-model parameters)."""
    mapping = _check_mapping("initial", initial)
    for name in mapping:
        if name in POSITION_NAMES:
            raise InvalidArgumentError(
                f"initial has {name!r}, a position: start and end are fitted by linear least "
                "squares and need no starting value", "initial")
    _check_names("initial", mapping, parameter_names(model), model)
    return {name: _check_value(f"initial[{name!r}]", value, model, name)
            for name, value in mapping.items()}


def check_bounds(model: SpeedModel, bounds, fixed: Mapping[str, Any]) -> Dict[str, Tuple[float, float]]:
    """``bounds`` as {name: (low, high)} with ``low < high`` inside the parameter's domain
    (infinite ends allowed where the domain is unbounded)."""
    mapping = _check_mapping("bounds", bounds)
    for name in mapping:
        if name in POSITION_NAMES:
            raise InvalidArgumentError(
                f"bounds has {name!r}, a position: start and end are fitted by linear least "
                "squares and take no bounds (fix them instead)", "bounds")
    use_end = "duration" not in fixed and "duration" not in mapping
    allowed = parameter_names(model) + (("end_time",) if use_end else ())
    if "end_time" in mapping and not use_end:
        raise InvalidArgumentError(
            "bounds has 'end_time' together with a fixed or bounded 'duration': the fit varies "
            "start_time and duration then; bound one of end_time or duration", "bounds")
    _check_names("bounds", mapping, allowed, model)
    out = {}
    for name, value in mapping.items():
        label = f"bounds[{name!r}]"
        pair = _pair(label, value)
        low, high, open_low = domain_of(model, name)
        lo, hi = pair
        if math.isnan(lo) or math.isnan(hi) or not lo < hi:
            raise InvalidArgumentError(f"{label} must be a pair (low, high) with low < high, got "
                                       f"{_short(value)}", label)
        if lo < low or hi > high:
            raise InvalidArgumentError(
                f"{label} must lie inside the domain of {name} "
                f"({'(' if open_low else '['}{low:g}, {high:g}]), got {_short(value)}", label)
        if name in model.discrete and math.floor(hi) < math.ceil(lo):
            raise InvalidArgumentError(f"{label} must hold an integer, got {_short(value)}",
                                       label)
        out[name] = (lo, hi)
    return out


def _pair(label: str, value) -> Tuple[float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ArgumentTypeError(f"{label} must be a pair (low, high) of real numbers, got "
                                f"{_short(value)}", label)
    numbers_ = []
    for item in value:
        if isinstance(item, (bool, np.bool_)) or not isinstance(item, numbers.Real):
            raise ArgumentTypeError(f"{label} must be a pair (low, high) of real numbers, got "
                                    f"{_short(value)}", label)
        numbers_.append(float(item))
    return numbers_[0], numbers_[1]


def position_vector(name: str, value, dims: int) -> Optional[np.ndarray]:
    """A fixed position as a (dims,) array: a number is broadcast to every axis."""
    if isinstance(value, tuple):
        if len(value) != dims:
            raise InvalidArgumentError(
                f"fixed[{name!r}] must be a number or have one value per axis ({dims}), got "
                f"{len(value)} values", f"fixed[{name!r}]")
        return np.array(value, dtype=float)
    return np.full(dims, float(value))
