"""The box and the starting values of a speed fit, from the segment and the data.

Box (default bounds): ``start_time`` from the window start (one segment duration earlier when
the duration is fixed or bounded) to just before the peak, ``end_time`` from just after the peak
to the window end, ``duration`` from 0.2 to 5 segment durations, ``amplitude`` >= 0 and the
model's shape bounds; ``bounds=`` overrides any of them. Starting values: the distance
travelled during the segment (trapezoidal integral of the speed) over 0.97 for the amplitude,
the duration that gives the model the observed peak speed, the start time that puts the model's
peak on the observed one, and the model's shape guess from the time of the observed peak;
``initial=`` and ``fixed=`` values override them.
"""

from __future__ import annotations

import math
from typing import Dict, Mapping, Sequence, Tuple

import numpy as np

from ..exceptions import InvalidArgumentError
from .models import SpeedModel
from .window import FitWindow

__all__ = ["parameter_box", "starting_values", "inside_box"]


def parameter_box(model: SpeedModel, names: Sequence[str], segment, window: FitWindow,
                  bounds: Mapping[str, Tuple[float, float]],
                  use_end: bool) -> Dict[str, Tuple[float, float]]:
    """{name: (low, high)} of the fit's parameters ``names`` (``end_time`` instead of
    ``duration`` when ``use_end``)."""
    span = float(segment.offset - segment.onset)
    dt = 1.0 / window.rate
    peak = float(segment.peak_time)
    grid = window.grid
    box = {
        "start_time": (float(grid[0]) - (0.0 if use_end else span), peak - dt),
        "end_time": (peak + dt, float(grid[-1]) + dt),
        "duration": (max(3.0 * dt, 0.2 * span), 5.0 * span + 10.0 * dt),
        "amplitude": (0.0, math.inf),
    }
    box.update(model.shape_bounds)
    box.update(bounds)
    box = {name: box[name] for name in names}
    if use_end and not box["start_time"][1] < box["end_time"][0]:
        raise InvalidArgumentError(
            f"bounds must keep start_time below end_time: start_time may reach "
            f"{box['start_time'][1]:.6g} s but end_time may fall to {box['end_time'][0]:.6g} s "
            "(a duration <= 0 has no movement)", "bounds")
    return box


def starting_values(model: SpeedModel, segment, window: FitWindow, peak_speed: float,
                    fixed: Mapping, initial: Mapping) -> Dict[str, float]:
    """Starting values of every speed-model parameter, and of ``end_time``."""
    time, speed = window.time, window.speed
    first, last = window.first, window.last
    span = float(segment.offset - segment.onset)
    if last > first:
        v_in, t_in = speed[first:last + 1], time[first:last + 1]
        distance = float(np.dot(0.5 * (v_in[1:] + v_in[:-1]), t_in[1:] - t_in[:-1]))
    else:
        distance = 0.0
    if not distance > 0:
        distance = peak_speed * span / 1.875
    peak_fraction = (float(segment.peak_time) - float(segment.onset)) / span if span > 0 else 0.5
    shape = model.shape_guess(peak_fraction)
    shape.update({k: v for k, v in initial.items() if k in model.shape_names})
    shape.update({k: v for k, v in fixed.items() if k in model.shape_names})
    fraction, ratio = model.peak(shape)
    amplitude = float(initial.get("amplitude", fixed.get("amplitude", distance / 0.97)))
    duration = float(initial.get("duration", fixed.get("duration",
                                                       ratio * amplitude / peak_speed)))
    start = float(initial.get("start_time", fixed.get(
        "start_time", float(segment.peak_time) - fraction * duration)))
    values = {"start_time": start, "duration": duration, "amplitude": amplitude,
              "end_time": start + duration}
    values.update(shape)
    return values


def inside_box(values: Dict[str, float], box: Mapping[str, Tuple[float, float]],
               free: Sequence[str]) -> None:
    """Move the starting values of the ``free`` parameters strictly inside the box (a
    millionth of its width from either end; the bounded optimizer needs an interior start)."""
    for name in free:
        lo, hi = box[name]
        value = float(values[name])
        if not math.isfinite(value):
            value = 0.5 * (lo + hi) if math.isfinite(lo + hi) else 1.0
        width = (hi - lo) if math.isfinite(hi - lo) else max(abs(value), 1.0)
        values[name] = min(max(value, lo + 1e-6 * width), hi - 1e-6 * width)
