"""Figures 1-3 and the minimum-effort column of Table I (paper Section II)."""

from __future__ import annotations

from pathlib import Path
from typing import List

from . import register


@register("figure1")
def figure1(output: Path, image_format: str) -> List[Path]:
    """Normalised velocities of the minimum-effort model, n = 1..10."""
    from ..minimum_effort import minimum_effort
    from ..plotting import plot_trajectories

    trajectories = [minimum_effort(0.0, 1.0, 1.0, order=n) for n in range(1, 11)]
    figure = plot_trajectories(trajectories, derivatives=(1,), normalized=True,
                               labels=[f"n = {n}" for n in range(1, 11)])
    figure.suptitle("Fig. 1: minimum-effort velocities, n = 1..10")
    path = output / f"figure1.{image_format}"
    figure.savefig(path, dpi=120)
    return [path]
