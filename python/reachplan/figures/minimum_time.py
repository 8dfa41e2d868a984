"""Figure 5, the minimum-time column of Table I (paper Section IV), and a comparison of the
minimum-time, minimum-effort and bounded-control minimum-effort profiles."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import List

from . import register

PRINTED_TABLE1 = {1: "1.0", 2: "2.0", 3: "2.0", 4: "2.343", 5: "2.584", 6: "2.823",
                  7: "3.039", 8: "3.242"}
"""The minimum-time column of Table I as printed in the paper."""


def midpoint_velocity(order: int) -> float:
    """Normalised velocity at the middle of the minimum-time movement, x'(T/2) T / L."""
    from ..minimum_time import minimum_time

    return minimum_time(0.0, 1.0, order=order, duration=1.0)(0.5, 1)


def _write_table(output: Path, stem: str, orders, with_printed: bool) -> List[Path]:
    rows = []
    for n in orders:
        row = {"n": n, "minimum_time": f"{midpoint_velocity(n):.15g}"}
        if with_printed:
            row["paper"] = PRINTED_TABLE1.get(n, "")
        rows.append(row)
    csv_path = output / f"{stem}.csv"
    with open(csv_path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    md_path = output / f"{stem}.md"
    header = "| n | minimum time, x'(1/2) |" + (" paper |" if with_printed else "")
    rule = "|---|---|" + ("---|" if with_printed else "")
    lines = [f"Normalised velocity at the middle point (Table I, minimum-time model): "
             f"vbar(1/2) = 2^(n-1) [1 + 2 sum_(1 <= s < n/2) (-1)^s cos^(n-1)(pi s / n)].",
             "", header, rule]
    for row in rows:
        line = f"| {row['n']} | {float(row['minimum_time']):.12f} |"
        if with_printed:
            line += f" {row['paper']} |"
        lines.append(line)
    md_path.write_text("\n".join(lines) + "\n")
    return [csv_path, md_path]


@register("table1_minimum_time")
def table1_minimum_time(output: Path, image_format: str) -> List[Path]:
    """The minimum-time column of Table I (n = 1..8, with the printed values) and the longer
    table n = 1..20."""
    paths = _write_table(output, "table1_minimum_time", range(1, 9), True)
    paths += _write_table(output, "table1_minimum_time_long", range(1, 21), False)
    return paths


@register("figure5")
def figure5(output: Path, image_format: str) -> List[Path]:
    """Normalised velocities of the minimum-time model, n = 1..10."""
    import matplotlib.pyplot as plt

    from ..minimum_time import minimum_time
    from ..plotting import plot_trajectories

    trajectories = [minimum_time(0.0, 1.0, order=n, duration=1.0) for n in range(1, 11)]
    figure = plot_trajectories(trajectories, derivatives=(1,), normalized=True,
                               labels=[f"n = {n}" for n in range(1, 11)], samples=2001,
                               figure=plt.figure(figsize=(6.4, 4.4)))
    figure.suptitle("Fig. 5: minimum-time velocities, n = 1..10")
    figure.tight_layout()
    path = output / f"figure5.{image_format}"
    figure.savefig(path, dpi=120)
    return [path]


@register("minimum_time_vs_effort")
def minimum_time_vs_effort(output: Path, image_format: str) -> List[Path]:
    """Minimum-time vs minimum-effort velocities of the same order (n = 3, 5), and the jerk
    of bounded-jerk minimum acceleration (n = 3, m = 2) at T = T_min, 1.2 T_min, 2 T_min."""
    import matplotlib.pyplot as plt
    import numpy as np

    from ..bounded_effort import bounded_effort
    from ..minimum_effort import minimum_effort
    from ..minimum_time import minimum_time

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4))
    s = np.linspace(0.0, 1.0, 1001)
    for n, style in ((3, "-"), (5, "--")):
        fast = minimum_time(0.0, 1.0, order=n, duration=1.0)
        smooth = minimum_effort(0.0, 1.0, 1.0, order=n)
        top.plot(s, fast(s, 1), style, color="C0", label=f"minimum time, n = {n}")
        top.plot(s, smooth(s, 1), style, color="C1", label=f"minimum effort, n = {n}")
    top.set_xlabel("normalised time s = t/T")
    top.set_ylabel("normalised velocity")
    top.legend(fontsize="small")
    top.grid(True, alpha=0.3)
    bound = 1.0
    t_min = minimum_time(0.0, 1.0, order=3, max_control=bound).duration
    for ratio in (1.0, 1.2, 2.0):
        plan = bounded_effort(0.0, 1.0, ratio * t_min, order=3, cost_order=2, max_control=bound)
        t = np.linspace(0.0, plan.duration, 2001)
        bottom.plot(t / plan.duration, plan(t, 3) / bound, label=f"T = {ratio:g} T_min")
    bottom.set_xlabel("normalised time s = t/T")
    bottom.set_ylabel("jerk / U")
    bottom.set_title("minimum acceleration with |jerk| <= U: bang-bang only at T = T_min",
                     fontsize="small")
    bottom.legend(fontsize="small")
    bottom.grid(True, alpha=0.3)
    figure.tight_layout()
    path = output / f"minimum_time_vs_effort.{image_format}"
    figure.savefig(path, dpi=120)
    return [path]
