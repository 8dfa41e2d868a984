"""Matplotlib figures of trajectories: position, velocity, acceleration and jerk panels.

matplotlib is a required dependency of reachplan. The functions here draw into a new (or a
given) :class:`matplotlib.figure.Figure` and return it; they never call ``show()``, so they
work with any backend, including the non-interactive ``Agg`` used for image files.

Multi-axis (2-D, 3-D, ...) movements are shown as one curve per trajectory: by default the
component along the straight line from ``start`` to ``end`` (position: the distance travelled
from ``start``), or one chosen axis with ``axis=``.
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import _validation
from .exceptions import ArgumentTypeError, InvalidArgumentError
from .trajectory import Trajectory, derivative_name

__all__ = ["plot_trajectories"]

_SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def _unit(length_unit: str, nu: int) -> str:
    """``m``, ``m/s``, ``m/s²``, ... for the nu-th derivative."""
    if nu == 0:
        return length_unit
    if nu == 1:
        return f"{length_unit}/s"
    return f"{length_unit}/s" + str(nu).translate(_SUPERSCRIPTS)


def _as_trajectories(trajectories) -> list[Trajectory]:
    if isinstance(trajectories, Trajectory):
        return [trajectories]
    if isinstance(trajectories, (str, bytes)) or not isinstance(trajectories, Iterable):
        raise ArgumentTypeError(
            "trajectories must be a Trajectory or a sequence of Trajectory objects, got "
            f"{_validation._short(trajectories)} of type {type(trajectories).__name__}",
            "trajectories",
        )
    items = list(trajectories)
    if not items:
        raise InvalidArgumentError("trajectories must hold at least one Trajectory, got []",
                                   "trajectories")
    for index, item in enumerate(items):
        if not isinstance(item, Trajectory):
            raise ArgumentTypeError(
                f"trajectories[{index}] must be a reachplan.Trajectory, got "
                f"{_validation._short(item)} of type {type(item).__name__}",
                "trajectories",
            )
    return items


def _per_trajectory(name: str, value, count: int, kind: type) -> list | None:
    """Validate an optional sequence with one entry per trajectory."""
    if value is None:
        return None
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Iterable):
        raise ArgumentTypeError(
            f"{name} must be a sequence with one entry per trajectory, got "
            f"{_validation._short(value)}",
            name,
        )
    items = list(value)
    if len(items) != count:
        raise InvalidArgumentError(
            f"{name} must have one entry per trajectory ({count}), got {len(items)}", name)
    for index, item in enumerate(items):
        if not isinstance(item, kind):
            raise ArgumentTypeError(
                f"{name}[{index}] must be a {kind.__name__}, got {_validation._short(item)}",
                name,
            )
    return items


def plot_trajectories(trajectories, *, derivatives: Sequence[int] = (0, 1, 2, 3),
                      labels: Sequence[str] | None = None, normalized: bool = False,
                      samples: int = 501, axis: int | None = None,
                      styles: Sequence[Mapping[str, Any]] | None = None,
                      title: str | None = None, length_unit: str = "m", figure=None):
    """Plot one or several trajectories, one panel per derivative.

    Parameters
    ----------
    trajectories : Trajectory or sequence of Trajectory
        The movements to show (one curve each per panel).
    derivatives : sequence of int, optional
        Derivative orders to show, one panel each, top to bottom: 0 position, 1 velocity,
        2 acceleration, 3 jerk (the default), 4 snap, ...
    labels : sequence of str, optional
        Legend labels, one per trajectory. Default: the model and its shape parameters; the
        legend is shown when there are several trajectories or labels are given.
    normalized : bool, optional
        If true, plot against normalised time ``s = (t - start_time) / duration`` (0..1) the
        normalised derivative ``x^(nu)(t) duration**nu / (end - start)``, with the position
        measured from ``start`` (the paper's figures: the normalised position runs from 0 to
        1). Otherwise plot physical units against time in s.
    samples : int, optional
        Samples per trajectory over ``[start_time, end_time]`` (at least 2; default 501).
    axis : int, optional
        For multi-axis movements, the index of the axis to show. Default: the component along
        the straight line from ``start`` to ``end``.
    styles : sequence of mapping, optional
        Matplotlib line properties per trajectory, e.g. ``[{"linewidth": 3}, {"ls": "--"}]``.
    title : str, optional
        Figure title.
    length_unit : str, optional
        Unit of the positions, for the axis labels (default ``"m"``).
    figure : matplotlib.figure.Figure, optional
        Draw into this (empty) figure instead of a new one.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes (``figure.axes``) are the panels, top to bottom, in the order of
        ``derivatives``; each holds one line per trajectory.

    Raises
    ------
    ArgumentTypeError
        If ``trajectories`` holds something other than Trajectory objects, or an argument has
        the wrong type.
    InvalidArgumentError
        If ``derivatives`` is empty or negative, ``samples < 2``, ``labels``/``styles`` do not
        have one entry per trajectory, ``axis`` is out of range, or ``normalized`` is asked for
        a movement that does not move (``start == end``).
    """
    import matplotlib.pyplot as plt

    items = _as_trajectories(trajectories)
    if isinstance(derivatives, (str, bytes)) or not isinstance(derivatives, Iterable):
        derivatives = [derivatives]
    orders = [_validation.integer("derivatives", d, minimum=0) for d in derivatives]
    if not orders:
        raise InvalidArgumentError("derivatives must name at least one derivative order, got []",
                                   "derivatives")
    samples = _validation.integer("samples", samples, minimum=2)
    labels = _per_trajectory("labels", labels, len(items), str)
    styles = _per_trajectory("styles", styles, len(items), Mapping)
    if axis is not None:
        axis = _validation.integer("axis", axis, minimum=0)
        for trajectory in items:
            if axis >= trajectory.dims:
                raise InvalidArgumentError(
                    f"axis must be below the number of axes of every trajectory "
                    f"({trajectory.dims}), got {axis}", "axis")
    if not isinstance(length_unit, str):
        raise ArgumentTypeError(f"length_unit must be a str, got {length_unit!r}", "length_unit")

    curves = [_curves(trajectory, orders, samples, normalized, axis) for trajectory in items]

    if figure is None:
        figure = plt.figure(figsize=(6.4, 1.9 * len(orders) + 0.9))
    panels = figure.subplots(len(orders), 1, sharex=True, squeeze=False)[:, 0]
    for index, (trajectory, (x, values)) in enumerate(zip(items, curves)):
        label = labels[index] if labels is not None else _default_label(trajectory)
        style = dict(styles[index]) if styles is not None else {}
        for panel, y in zip(panels, values):
            panel.plot(x, y, label=label, **style)
    projected = all(trajectory.dims > 1 for trajectory in items) and axis is None
    for panel, nu in zip(panels, orders):
        name = derivative_name(nu)
        if nu == 0 and projected:
            name = "distance from start"
        if normalized:
            panel.set_ylabel(f"normalised\n{name}")
        else:
            panel.set_ylabel(f"{name}\n({_unit(length_unit, nu)})")
        panel.grid(True, alpha=0.3)
    panels[-1].set_xlabel("normalised time τ = (t − t₀)/T" if normalized else "time t (s)")
    if normalized:
        panels[-1].set_xlim(0.0, 1.0)
    if len(items) > 1 or labels is not None:
        panels[0].legend(fontsize="small", loc="best")
    if title is not None:
        figure.suptitle(title)
    figure.tight_layout()
    return figure


def _curves(trajectory: Trajectory, orders: list[int], samples: int, normalized: bool,
            axis: int | None) -> tuple[np.ndarray, list[np.ndarray]]:
    """(abscissa, [curve per derivative order]) of one trajectory."""
    s = np.linspace(0.0, 1.0, samples)
    t = trajectory.start_time + trajectory.duration * s
    start = np.atleast_1d(trajectory.start)
    displacement = np.atleast_1d(trajectory.end) - start
    if trajectory.dims == 1 or axis is not None:
        component = 0 if axis is None else axis
        direction = np.zeros(trajectory.dims)
        direction[component] = 1.0
        length = float(displacement[component])
    else:
        length = float(np.linalg.norm(displacement))
        direction = displacement / length if length > 0.0 else np.eye(trajectory.dims)[0]
    if normalized and length == 0.0:
        raise InvalidArgumentError(
            f"normalized=True needs a movement with end != start (along the plotted axis), got "
            f"start={trajectory.start!r}, end={trajectory.end!r}", "normalized")
    project = trajectory.dims > 1 and axis is None
    values = []
    for nu in orders:
        y = np.asarray(trajectory(t, nu), dtype=float).reshape(samples, trajectory.dims)
        if project:
            # Along the line: position is the distance travelled from start.
            y = (y - start if nu == 0 else y) @ direction
        else:
            component = 0 if axis is None else axis
            y = y[:, component]
            if nu == 0 and normalized:
                y = y - start[component]
        if normalized:
            y = y * (trajectory.duration ** nu / length)
        values.append(y)
    return (s if normalized else t), values


def _default_label(trajectory: Trajectory) -> str:
    shape = {k: v for k, v in trajectory.parameters.items()
             if k not in ("start", "end", "duration", "start_time") and v is not None}
    inner = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                      for k, v in shape.items())
    return f"{trajectory.model}({inner})"
