"""Figure 4: velocity and acceleration of the weighted-acceleration family (paper Sec. III).

The family (30): minimum jerk (n = 3) with position and velocity fixed at both ends and the
accelerations weighted with the normalised weight ``wbar = w T`` (criterion 26); ``wbar = 0``
gives eq. 24 (natural accelerations), ``wbar = inf`` the conventional minimum-jerk model (25).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import List

from . import register

#: Normalised acceleration weights shown in Fig. 4.
FIGURE4_WEIGHTS = (0.0, 1.0, 6.0, 12.0, 60.0, 1000.0, math.inf)


@register("figure4")
def figure4(output: Path, image_format: str) -> List[Path]:
    """Normalised velocity and acceleration of eq. 30 for wbar in :data:`FIGURE4_WEIGHTS`."""
    from ..boundary import weighted
    from ..minimum_effort import minimum_effort
    from ..plotting import plot_trajectories

    trajectories = []
    labels = []
    for wbar in FIGURE4_WEIGHTS:
        entry = weighted(0.0, normalized_weight=wbar)
        trajectories.append(minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, entry],
                                           final=[0.0, entry]))
        labels.append("w̄ = ∞" if math.isinf(wbar) else f"w̄ = {wbar:g}")
    figure = plot_trajectories(trajectories, derivatives=(1, 2), normalized=True, labels=labels)
    figure.suptitle("Fig. 4: weighted accelerations (eq. 30), velocity and acceleration")
    figure.tight_layout()
    path = output / f"figure4.{image_format}"
    figure.savefig(path, dpi=120)
    return [path]
