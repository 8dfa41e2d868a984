"""Figures 1-3 and the minimum-effort column of Table I (paper Section II).

Every curve is computed with the public API (:func:`reachplan.minimum_effort`,
:func:`reachplan.beta_profile`) for a unit movement (start 0, end 1, duration 1), so the
plotted values are the normalised velocity ``xdot(t) T / L`` against ``tau = t / T``.
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Sequence

from . import register, register_table1_column, write_table

__all__ = [
    "FIGURE1_ORDERS",
    "FIGURE2_ORDERS",
    "FIGURE3_SHAPES",
    "TABLE_ORDERS",
    "figure1",
    "figure2",
    "figure3",
    "minimum_effort_midpoint_velocity",
    "table1_minimum_effort",
]

FIGURE1_ORDERS = tuple(range(1, 11))
"""Orders n of Figure 1."""

FIGURE2_ORDERS = ((3, True), (3.25, False), (3.5, False), (3.75, False), (4, True))
"""(order, is_integer_thick_line) of Figure 2."""

FIGURE3_SHAPES = ((3, 3), (2, 4), (3, 5), (4, 2), (5, 3))
"""(a, b) of the Beta profiles of Figure 3: symmetric (minimum jerk), then skewed early
(a < b, peak before the middle) and late (a > b)."""

TABLE_ORDERS = tuple(range(1, 21))
"""Orders n of the extended minimum-effort table."""

_DPI = 150


def _save(figure, output: Path, name: str, image_format: str) -> List[Path]:
    path = Path(output) / f"{name}.{image_format}"
    figure.savefig(path, dpi=_DPI)
    return [path]


def _unit_movement_velocity_figure(trajectories, labels, styles, title, colors=None):
    from ..plotting import plot_trajectories

    if colors is not None:
        styles = [dict(style, color=color) for style, color in zip(styles, colors)]
    figure = plot_trajectories(trajectories, derivatives=(1,), normalized=True, labels=labels,
                               styles=styles, title=title, samples=801)
    figure.set_size_inches(6.4, 4.4)
    panel = figure.axes[0]
    panel.set_ylabel("normalised velocity  ẋ T / L")
    panel.set_ylim(bottom=0.0)
    figure.tight_layout()
    return figure


@register("figure1")
def figure1(output: Path, image_format: str) -> List[Path]:
    """Fig. 1: normalised velocities of the minimum-effort model, n = 1..10."""
    import matplotlib

    from ..minimum_effort import minimum_effort

    trajectories = [minimum_effort(0.0, 1.0, 1.0, order=n) for n in FIGURE1_ORDERS]
    colormap = matplotlib.colormaps["viridis"]
    count = len(FIGURE1_ORDERS)
    colors = [colormap(i / (count - 1) * 0.9) for i in range(count)]
    figure = _unit_movement_velocity_figure(
        trajectories, [f"n = {n}" for n in FIGURE1_ORDERS], [{"linewidth": 1.4}] * count,
        "Fig. 1. Normalised velocities, minimum-effort model, n = 1, …, 10", colors)
    figure.axes[0].legend(fontsize="small", ncol=2, loc="upper right")
    return _save(figure, output, "figure1", image_format)


@register("figure2")
def figure2(output: Path, image_format: str) -> List[Path]:
    """Fig. 2: integer orders n = 3, 4 (thick) and fractional n = 3.25, 3.5, 3.75 (thin)."""
    from ..minimum_effort import minimum_effort

    trajectories = [minimum_effort(0.0, 1.0, 1.0, order=n) for n, _ in FIGURE2_ORDERS]
    labels = [f"n = {n:g}" + (" (integer)" if thick else " (fractional)")
              for n, thick in FIGURE2_ORDERS]
    styles = [{"linewidth": 2.8 if thick else 1.0, "color": color}
              for (_, thick), color in zip(FIGURE2_ORDERS,
                                           ("C0", "C1", "C2", "C3", "C4"))]
    figure = _unit_movement_velocity_figure(
        trajectories, labels, styles,
        "Fig. 2. Normalised velocities, integer and fractional orders")
    figure.axes[0].legend(fontsize="small", loc="upper right")
    return _save(figure, output, "figure2", image_format)


@register("figure3")
def figure3(output: Path, image_format: str) -> List[Path]:
    """Fig. 3: symmetric and asymmetric Beta velocity profiles I_tau(a, b), peaks marked.

    The dots mark the peak at tau = (a - 1) / (a + b - 2)."""
    from ..minimum_effort import beta_profile

    trajectories = [beta_profile(0.0, 1.0, 1.0, a=a, b=b) for a, b in FIGURE3_SHAPES]

    def describe(a, b):
        kind = "symmetric" if a == b else ("peak early" if a < b else "peak late")
        return f"a = {a}, b = {b} ({kind})"

    labels = [describe(a, b) for a, b in FIGURE3_SHAPES]
    styles = [{"linewidth": 2.4 if a == b else 1.4, "linestyle": "-" if a <= b else "--"}
              for a, b in FIGURE3_SHAPES]
    figure = _unit_movement_velocity_figure(
        trajectories, labels, styles,
        "Fig. 3. Normalised velocities of symmetric and asymmetric Beta profiles")
    panel = figure.axes[0]
    for line, trajectory in zip(panel.get_lines(), trajectories):
        panel.plot([trajectory.peak_speed_time], [trajectory.peak_speed], marker="o",
                   markersize=4, color=line.get_color(), linestyle="none")
    top = max(trajectory.peak_speed for trajectory in trajectories)
    panel.set_ylim(0.0, 1.4 * top)
    panel.legend(handles=panel.get_lines()[:len(trajectories)], fontsize="small",
                 loc="upper center", ncol=2)
    figure.tight_layout()
    return _save(figure, output, "figure3", image_format)


@register_table1_column("minimum effort")
def minimum_effort_midpoint_velocity(orders: Sequence[int]) -> List[float]:
    """Normalised velocity at the middle point of the rest-to-rest minimum-effort movement,
    ``xdot(T/2) T / L``, for each order (Table I, first column)."""
    from ..minimum_effort import minimum_effort

    return [minimum_effort(0.0, 1.0, 1.0, order=n)(0.5, 1) for n in orders]


@register("table1_minimum_effort")
def table1_minimum_effort(output: Path, image_format: str) -> List[Path]:
    """The minimum-effort column of Table I extended to n = 1..20 (CSV and Markdown).

    Writes ``table1_minimum_effort.csv`` and ``table1_minimum_effort.md``."""
    return write_table(
        Path(output) / "table1_minimum_effort", TABLE_ORDERS, columns=["minimum effort"],
        title="Table I (extended), minimum-effort model: normalised velocity at the middle "
              "point, xdot(T/2) T/L (the paper lists n = 1..8)")
