"""Natural and weighted boundary conditions (paper Section III).

Every boundary entry of :func:`reachplan.minimum_effort` — the ``start`` and ``end`` positions
and each derivative in ``initial`` / ``final`` — may be

- a number: fixed (a hard condition);
- :data:`natural`: free, settled by the optimisation (eqs. 19-23, with the corrected signs of
  docs/boundary-conditions.md);
- :func:`weighted` ``(target, weight)``: the soft penalty ``1/2 weight (x^(i) - target)^2``
  of criterion (26) (weight 0 = natural, weight inf = fixed).

A whole end may instead carry a symmetric positive semi-definite weight matrix over several
orders (Sec. III, comment 1): ``initial=weighted_state(targets, weight_matrix, orders=...)``.

Weights have units: the weight of derivative ``i`` in a problem of order ``n`` scales like
``T^(2i+1-2n)``. Its normalised form ``wbar_i = w_i T^(2n-1-2i)`` (:func:`normalize_weight`)
is what compares across durations; for the minimum-jerk family of eq. 30 it is ``wbar = w T``.

The entry objects are frozen values of the Rust core's canonical form; the core normalises the
weights, checks uniqueness (:class:`~reachplan.exceptions.IllPosedProblemError`) and conditioning
(:class:`~reachplan.exceptions.IllConditionedError`) and minimises criterion (26) directly.
"""

from __future__ import annotations

import numpy as np

from . import _core
from .exceptions import InvalidArgumentError

__all__ = [
    "natural",
    "weighted",
    "weighted_state",
    "Weighted",
    "WeightedState",
    "normalize_weight",
    "physical_weight",
    "BoundaryTrajectory",
    "CONDITION_LIMIT",
]

CONDITION_LIMIT: float = _core.BOUNDARY_CONDITION_LIMIT
"""Largest condition estimate accepted before :class:`IllConditionedError` is raised."""

natural = _core.natural
"""The natural (free) boundary entry, e.g. ``initial=[0.0, natural]``."""

Weighted = _core.Weighted
WeightedState = _core.WeightedState


def weighted(target, weight=None, *, normalized_weight=None) -> Weighted:
    """A soft boundary entry for :func:`~reachplan.minimum_effort` (criterion 26).

    Parameters
    ----------
    target : float or array_like
        Desired value of the entry's derivative (m/s**i); per axis for multi-axis movements
        (per plan in :func:`~reachplan.plan_batch`).
    weight : float or array_like, optional
        Physical weight >= 0 (see :func:`normalize_weight` for its units); 0 is natural and
        ``math.inf`` is fixed. Arrays (one weight per plan) are for ``plan_batch``.
    normalized_weight : float or array_like, optional
        The dimensionless ``wbar_i = w_i T^(2n-1-2i)`` instead (eq. 30 uses ``wbar = w T``).

    Exactly one of ``weight`` and ``normalized_weight`` must be given.

    Examples
    --------
    >>> import reachplan as rp
    >>> reach = rp.minimum_effort(0.0, 1.0, 1.0, order=3,
    ...                           initial=[0.0, rp.weighted(0.0, 12.0)],
    ...                           final=[0.0, rp.weighted(0.0, 12.0)])
    >>> round(reach(0.5, nu=1), 12)   # 15 (wbar + 10) / (8 (wbar + 12)), eq. 30
    1.71875
    """
    return Weighted(target, weight, normalized_weight=normalized_weight)


def weighted_state(targets, weight_matrix=None, *, orders=None, normalized_weight_matrix=None):
    """A matrix-weighted end state for ``initial=`` / ``final=`` (Sec. III, comment 1).

    Parameters
    ----------
    targets : array_like, shape (k,) or (k, dims)
        Desired values of the derivatives of ``orders`` (m/s**i), per axis optionally.
    weight_matrix : array_like, shape (k, k), optional
        Symmetric positive semi-definite physical weight ``W`` (entry ``ij`` scales like
        ``T^(i+j+1-2n)``).
    orders : sequence of int, optional
        Derivative orders of the rows (0 = position). Default ``1, ..., k`` (velocity, ...).
    normalized_weight_matrix : array_like, shape (k, k), optional
        The dimensionless ``Wbar_ij = W_ij T^(2n-1-i-j)`` instead of ``weight_matrix``.

    Exactly one of the two matrices must be given. The penalty is
    ``1/2 (x_S - targets)^T W (x_S - targets)``, the same matrix on every axis. Derivative
    orders 1..n-1 not listed are natural; the position (order 0) is still governed by
    ``start`` / ``end``.
    """
    if (weight_matrix is None) == (normalized_weight_matrix is None):
        given = "both" if weight_matrix is not None else "neither"
        raise InvalidArgumentError(
            f"weight_matrix must be given, or else normalized_weight_matrix (exactly one of "
            f"them), got {given}", "weight_matrix")
    if weight_matrix is not None:
        return WeightedState(targets, weight_matrix, orders, False)
    return WeightedState(targets, normalized_weight_matrix, orders, True)


def _convert(weight, order, derivative, duration, to_normalized: bool):
    name = "weight" if to_normalized else "normalized_weight"
    weights = _core.as_real_array(name, weight)
    durations = _core.as_real_array("duration", duration)
    try:
        shape = np.broadcast_shapes(weights.shape, durations.shape)
    except ValueError:
        raise InvalidArgumentError(
            f"duration must be one value or one per weight (shape {weights.shape}), got shape "
            f"{durations.shape}", "duration") from None
    result = _core.convert_weights(weights.ravel(), order, derivative, durations.ravel(),
                                   to_normalized)
    return float(result[0]) if shape == () else result.reshape(shape)


def normalize_weight(weight, *, order, derivative, duration):
    """The normalised weight ``wbar = weight * duration**(2 order - 1 - 2 derivative)``.

    Parameters
    ----------
    weight : float or array_like
        Physical weight of the penalty ``1/2 weight (x^(derivative) - target)^2``.
    order : int
        Order n of the criterion.
    derivative : int
        Derivative order of the entry, 0 (position) to ``order - 1``.
    duration : float or array_like
        Movement time T, s (one value, or one per weight).

    Returns
    -------
    float or numpy.ndarray
        Dimensionless weight (docs/notation.md); 0 and inf are kept.
    """
    return _convert(weight, order, derivative, duration, True)


def physical_weight(normalized_weight, *, order, derivative, duration):
    """Inverse of :func:`normalize_weight`:
    ``weight = wbar * duration**(2 derivative + 1 - 2 order)``."""
    return _convert(normalized_weight, order, derivative, duration, False)


BoundaryTrajectory = _core.BoundaryTrajectory
