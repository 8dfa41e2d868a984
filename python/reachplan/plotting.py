"""Matplotlib figures of trajectories: position, velocity, acceleration and jerk panels.

matplotlib is a required dependency; the functions return the Figure and never show it.
"""

from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from . import _validation
from .exceptions import ArgumentTypeError, InvalidArgumentError
from .trajectory import Trajectory, derivative_name

__all__ = ["plot_trajectories"]

_UNITS = ("m", "m/s", "m/s²", "m/s³", "m/s⁴")


def plot_trajectories(trajectories: Iterable[Trajectory], *, derivatives: Sequence[int] = (0, 1, 2, 3),
                      labels: Sequence[str] | None = None, normalized: bool = False,
                      samples: int = 501, axis: int | None = None, figure=None):
    """Plot one or several trajectories, one panel per derivative.

    Parameters
    ----------
    trajectories : iterable of Trajectory
    derivatives : sequence of int, optional
        Derivative orders to show (0 position, 1 velocity, ...), one panel each.
    labels : sequence of str, optional
        Legend labels, one per trajectory (default: the model and its shape parameters).
    normalized : bool, optional
        Plot against normalised time s = (t - start_time)/T with the normalised derivative
        ``x^(nu) T^nu / L`` (the paper's figures), instead of physical units.
    samples : int, optional
        Samples per trajectory.
    axis : int, optional
        For multi-axis movements, the axis to show; default the speed-like norm along the
        straight line (position: distance from the start).
    figure : matplotlib.figure.Figure, optional
        Draw into this figure instead of a new one.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    trajectories = list(trajectories)
    if not trajectories or not all(isinstance(t, Trajectory) for t in trajectories):
        raise ArgumentTypeError(
            "trajectories must be a non-empty sequence of reachplan.Trajectory objects, got "
            f"{trajectories!r}"[:200], "trajectories")
    derivatives = [_validation.integer("derivatives", d, minimum=0) for d in derivatives]
    samples = _validation.integer("samples", samples, minimum=2)
    if labels is not None and len(labels) != len(trajectories):
        raise InvalidArgumentError(
            f"labels must have one entry per trajectory ({len(trajectories)}), got {len(labels)}",
            "labels")
    if figure is None:
        figure = plt.figure(figsize=(6.4, 1.9 * len(derivatives) + 0.6))
    panels = figure.subplots(len(derivatives), 1, sharex=True, squeeze=False)[:, 0]
    for index, trajectory in enumerate(trajectories):
        s = np.linspace(0.0, 1.0, samples)
        t = trajectory.start_time + trajectory.duration * s
        label = labels[index] if labels is not None else _default_label(trajectory)
        direction = None
        if not trajectory.is_scalar and axis is None:
            displacement = np.atleast_1d(trajectory.end) - np.atleast_1d(trajectory.start)
            norm = np.linalg.norm(displacement)
            direction = displacement / norm if norm > 0 else np.eye(trajectory.dims)[0]
        for panel, nu in zip(panels, derivatives):
            values = trajectory(t, nu)
            if not trajectory.is_scalar:
                if axis is not None:
                    values = values[:, _validation.integer("axis", axis, minimum=0)]
                else:
                    if nu == 0:
                        values = values - np.atleast_1d(trajectory.start)
                    values = values @ direction
            x = s if normalized else t
            if normalized:
                scale = trajectory.duration ** nu / max(trajectory.distance, 1e-300)
                offset = 0.0 if (nu > 0 or not trajectory.is_scalar) else trajectory.start
                values = (values - offset) * scale
            panel.plot(x, values, label=label)
    for panel, nu in zip(panels, derivatives):
        name = derivative_name(nu)
        unit = "" if normalized else f" ({_UNITS[nu]})" if nu < len(_UNITS) else ""
        panel.set_ylabel(("normalised " if normalized else "") + name + unit)
        panel.grid(True, alpha=0.3)
    panels[-1].set_xlabel("normalised time s = t/T" if normalized else "time (s)")
    if len(trajectories) > 1 or labels is not None:
        panels[0].legend(fontsize="small")
    figure.tight_layout()
    return figure


def _default_label(trajectory: Trajectory) -> str:
    shape = {k: v for k, v in trajectory.parameters.items()
             if k not in ("start", "end", "duration", "start_time")}
    inner = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                      for k, v in shape.items())
    return f"{trajectory.model}({inner})"
