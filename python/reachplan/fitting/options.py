"""The option groups of a fit as small frozen value objects, each checked when it is made.

:func:`reachplan.fit` takes its options as keyword arguments and groups them here:
:class:`PreprocessingOptions` (for :func:`reachplan.preprocess`), :class:`SegmentationOptions`
(for :func:`reachplan.segment_movements`) and :class:`FitOptions` (the model and how it is
fitted). A wrong type is an :class:`~reachplan.exceptions.ArgumentTypeError`, a wrong value an
:class:`~reachplan.exceptions.InvalidArgumentError`, both naming the option; range checks that
depend on the recording (a cutoff below the Nyquist frequency, ...) stay with the function that
uses the option.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
from types import MappingProxyType
from typing import Any, Mapping, Optional, Tuple

import numpy as np

from .. import _validation
from ..exceptions import ArgumentTypeError, InvalidArgumentError
from .covariance import COVARIANCE_METHODS
from .models import SpeedModel, get_model
from .parameters import check_bounds, check_fixed, check_initial

__all__ = ["PreprocessingOptions", "SegmentationOptions", "FitOptions"]


def _optional_positive(name: str, value) -> Optional[float]:
    return None if value is None else _validation.positive(name, value)


def _non_negative(name: str, value) -> float:
    number = _validation.real(name, value)
    if not (math.isfinite(number) and number >= 0):
        raise InvalidArgumentError(f"{name} must be a finite number >= 0, got {number!r}", name)
    return number


def _flag(name: str, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} must be True or False, got {value!r} of type "
                                f"{type(value).__name__}", name)
    return bool(value)


def _choice(name: str, value, choices) -> str:
    if not isinstance(value, str):
        raise ArgumentTypeError(f"{name} must be one of {', '.join(map(repr, choices))}, got "
                                f"{value!r} of type {type(value).__name__}", name)
    if value not in choices:
        raise InvalidArgumentError(f"{name} must be one of {', '.join(map(repr, choices))}, got "
                                   f"{value!r}", name)
    return value


@functools.lru_cache(maxsize=None)
def _keyword_names(function_path: str) -> Tuple[str, ...]:
    module_name, function_name = function_path.rsplit(".", 1)
    module = __import__(module_name, fromlist=[function_name])
    parameters = inspect.signature(getattr(module, function_name)).parameters.values()
    return tuple(p.name for p in parameters if p.kind is inspect.Parameter.KEYWORD_ONLY)


def _further(name: str, mapping, function_path: str, explicit: Tuple[str, ...]):
    """Further keyword options of a function: a mapping of its keyword-only names other than
    the ``explicit`` ones (which have their own arguments)."""
    if mapping is None:
        return MappingProxyType({})
    if not isinstance(mapping, Mapping):
        raise ArgumentTypeError(f"{name} must be a mapping of option names to values, got "
                                f"{mapping!r} of type {type(mapping).__name__}", name)
    allowed = tuple(n for n in _keyword_names(function_path) if n not in explicit)
    for key in mapping:
        if key not in allowed:
            raise InvalidArgumentError(
                f"{name} has unknown option {key!r}; {function_path.rsplit('.', 1)[1]} takes "
                f"{', '.join(allowed)} here", name)
    return MappingProxyType(dict(mapping))


class _Frozen:
    """Pickling of the frozen option classes (their mappings are read-only views)."""

    def __reduce__(self):
        values = [getattr(self, f.name) for f in dataclasses.fields(self)]
        return (type(self), tuple(dict(v) if isinstance(v, MappingProxyType) else v
                                  for v in values))


@dataclasses.dataclass(frozen=True)
class PreprocessingOptions(_Frozen):
    """Options of :func:`reachplan.preprocess`: resampling ``rate`` (Hz or None), low-pass
    ``cutoff`` (Hz or None), Butterworth ``filter_order`` per pass, longest interpolated gap
    ``max_gap`` (s), ``differentiation`` ("central" or "savgol") and ``further`` options
    (``interpolation``, ``max_speed``, ``jump_ratio``, ...)."""

    rate: Optional[float] = None
    cutoff: Optional[float] = 10.0
    filter_order: int = 2
    max_gap: float = 0.05
    differentiation: str = "central"
    further: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "rate", _optional_positive("rate", self.rate))
        set_(self, "cutoff", _optional_positive("cutoff", self.cutoff))
        set_(self, "filter_order", _validation.integer("filter_order", self.filter_order,
                                                       minimum=1))
        set_(self, "max_gap", _non_negative("max_gap", self.max_gap))
        set_(self, "differentiation", _choice("differentiation", self.differentiation,
                                              ("central", "savgol")))
        set_(self, "further", _further("preprocessing", self.further,
                                       "reachplan.preprocessing.preprocess",
                                       ("rate", "cutoff", "filter_order", "max_gap",
                                        "differentiation")))

    def keywords(self) -> dict:
        """The keyword arguments of :func:`reachplan.preprocess`."""
        return dict(rate=self.rate, cutoff=self.cutoff, filter_order=self.filter_order,
                    max_gap=self.max_gap, differentiation=self.differentiation, **self.further)


@dataclasses.dataclass(frozen=True)
class SegmentationOptions(_Frozen):
    """Options of :func:`reachplan.segment_movements`: onset/offset ``threshold`` (fraction of
    the peak speed), ``min_duration`` (s), ``dwell`` (s), ``min_peak_speed`` (m/s or None) and
    ``further`` options (``noise_ratio``)."""

    threshold: float = 0.05
    min_duration: float = 0.1
    dwell: float = 0.0
    min_peak_speed: Optional[float] = None
    further: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        set_ = object.__setattr__
        threshold = _validation.real("threshold", self.threshold)
        if not 0.0 < threshold < 1.0:
            raise InvalidArgumentError(f"threshold must be a fraction of the peak speed in "
                                       f"(0, 1), got {threshold!r}", "threshold")
        set_(self, "threshold", threshold)
        set_(self, "min_duration", _non_negative("min_duration", self.min_duration))
        set_(self, "dwell", _non_negative("dwell", self.dwell))
        set_(self, "min_peak_speed", None if self.min_peak_speed is None
             else _non_negative("min_peak_speed", self.min_peak_speed))
        set_(self, "further", _further("segmentation", self.further,
                                       "reachplan.segmentation.segment_movements",
                                       ("threshold", "min_duration", "dwell",
                                        "min_peak_speed")))

    def keywords(self) -> dict:
        """The keyword arguments of :func:`reachplan.segment_movements`."""
        return dict(threshold=self.threshold, min_duration=self.min_duration, dwell=self.dwell,
                    min_peak_speed=self.min_peak_speed, **self.further)


@dataclasses.dataclass(frozen=True)
class FitOptions(_Frozen):
    """How one model is fitted to one segment: the ``model`` name, parameters held ``fixed``,
    ``bounds`` overriding the default ones, ``initial`` values, the window ``margin`` (times
    the segment duration on each side), the ``covariance`` method ("noise", "hac",
    "classic") and whether the model is passed through the preprocessing (``filter_model``).
    ``fixed``, ``bounds`` and ``initial`` are checked against the model's parameters and
    their domains (:mod:`reachplan.fitting.parameters`)."""

    model: str = "minimum_jerk"
    fixed: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    bounds: Mapping[str, Tuple[float, float]] = dataclasses.field(default_factory=dict)
    initial: Mapping[str, float] = dataclasses.field(default_factory=dict)
    margin: float = 0.5
    covariance: str = "noise"
    filter_model: bool = True

    def __post_init__(self):
        set_ = object.__setattr__
        adapter = get_model(self.model)
        fixed = check_fixed(adapter, self.fixed)
        set_(self, "fixed", MappingProxyType(fixed))
        set_(self, "bounds", MappingProxyType(check_bounds(adapter, self.bounds, fixed)))
        set_(self, "initial", MappingProxyType(check_initial(adapter, self.initial)))
        set_(self, "margin", _non_negative("margin", self.margin))
        set_(self, "covariance", _choice("covariance", self.covariance, COVARIANCE_METHODS))
        set_(self, "filter_model", _flag("filter_model", self.filter_model))

    @property
    def adapter(self) -> SpeedModel:
        """The model's adapter (:mod:`reachplan.fitting.models`)."""
        return get_model(self.model)

    @property
    def use_end(self) -> bool:
        """The optimizer varies ``end_time`` (not ``duration``): neither fixed nor bounded."""
        return "duration" not in self.fixed and "duration" not in self.bounds
