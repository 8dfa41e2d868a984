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

The criterion (26) is minimised directly over polynomials of degree ``2n - 1`` in the Rust core
(never through the printed natural conditions, whose signs are wrong for odd ``n - 1 - i``).
Non-unique requests raise :class:`~reachplan.exceptions.IllPosedProblemError`; requests that
float64 cannot solve to the documented accuracy raise
:class:`~reachplan.exceptions.IllConditionedError`.
"""

from __future__ import annotations

import math
import numbers
from types import MappingProxyType
from typing import Any, Mapping

import numpy as np

from . import _core, _validation
from .exceptions import ArgumentTypeError, InvalidArgumentError
from .trajectory import Trajectory

__all__ = [
    "natural",
    "weighted",
    "weighted_state",
    "Weighted",
    "WeightedState",
    "normalize_weight",
    "physical_weight",
    "BoundaryTrajectory",
    "BoundaryBatch",
    "plan_batch",
    "CONDITION_LIMIT",
]

CONDITION_LIMIT: float = _core.BOUNDARY_CONDITION_LIMIT
"""Largest condition estimate accepted before :class:`IllConditionedError` is raised."""

_FIXED, _NATURAL, _WEIGHTED = 0, 1, 2


# ------------------------------------------------------------------------------ natural
class _Natural:
    """The natural (free) boundary condition: the entry is settled by the optimisation."""

    __slots__ = ()
    _reachplan_boundary_entry = True
    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "reachplan.natural"

    def __reduce__(self):
        return "natural"

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self


natural = _Natural()
"""Sentinel for a natural (free) boundary entry, e.g. ``initial=[0.0, natural]``."""


# ------------------------------------------------------------------------------ weights
def _exponent(order: int, derivative: int) -> int:
    return 2 * order - 1 - 2 * derivative


def _order_and_derivative(order, derivative) -> tuple[int, int]:
    order = _validation.integer("order", order, minimum=1)
    derivative = _validation.integer("derivative", derivative, minimum=0)
    if derivative >= order:
        raise InvalidArgumentError(
            f"derivative must be an integer from 0 to order - 1 = {order - 1}, got {derivative}",
            "derivative",
        )
    return order, derivative


def _weight_value(name: str, value):
    """A weight >= 0 (inf allowed): float, or a read-only float array."""
    if type(value) is float:
        if not value >= 0.0:
            raise InvalidArgumentError(
                f"{name} must be >= 0 (0 = natural, inf = fixed), got {value!r}", name)
        return value
    if isinstance(value, (np.ndarray, list, tuple)):
        array = np.array(value, dtype=float)
        if array.ndim == 0:
            return _weight_value(name, float(array))
        if np.any(np.isnan(array)) or np.any(array < 0):
            bad = array[np.isnan(array) | (array < 0)][0]
            raise InvalidArgumentError(
                f"{name} must be >= 0 (0 = natural, inf = fixed), got {float(bad)!r}", name)
        array.setflags(write=False)
        return array
    number = _validation.real(name, value)
    if not number >= 0.0:
        raise InvalidArgumentError(
            f"{name} must be >= 0 (0 = natural, inf = fixed), got {number!r}", name)
    return number


def normalize_weight(weight, *, order, derivative, duration):
    """The normalised weight ``wbar = weight * duration**(2 order - 1 - 2 derivative)``.

    Parameters
    ----------
    weight : float or array_like
        Physical weight of the penalty ``1/2 weight (x^(derivative) - target)^2``, in units of
        ``(m/s**(2 order - 1))**2 / (m/s**derivative)**2`` so that it adds to the effort term.
    order : int
        Order n of the criterion.
    derivative : int
        Derivative order of the entry, 0 (position) to ``order - 1``.
    duration : float or array_like
        Movement time T, s.

    Returns
    -------
    float or numpy.ndarray
        Dimensionless weight (NOTES.md point 3); 0 and inf are kept.
    """
    order, derivative = _order_and_derivative(order, derivative)
    weight = _weight_value("weight", weight)
    duration = _durations(duration)
    with np.errstate(invalid="ignore"):
        scaled = np.where(np.isinf(weight) | (np.asarray(weight) == 0), weight,
                          np.asarray(weight) * np.asarray(duration) ** _exponent(order, derivative))
    return float(scaled) if np.ndim(scaled) == 0 else scaled


def physical_weight(normalized_weight, *, order, derivative, duration):
    """Inverse of :func:`normalize_weight`: ``weight = wbar * duration**(2 derivative + 1 - 2 order)``."""
    order, derivative = _order_and_derivative(order, derivative)
    normalized = _weight_value("normalized_weight", normalized_weight)
    duration = _durations(duration)
    with np.errstate(invalid="ignore"):
        scaled = np.where(np.isinf(normalized) | (np.asarray(normalized) == 0), normalized,
                          np.asarray(normalized) * np.asarray(duration) ** -_exponent(order, derivative))
    return float(scaled) if np.ndim(scaled) == 0 else scaled


def _durations(duration):
    if isinstance(duration, (int, float)) and not isinstance(duration, bool):
        return _validation.positive("duration", duration)
    array = np.asarray(duration, dtype=float)
    if array.ndim == 0:
        return _validation.positive("duration", float(array))
    if not np.all(np.isfinite(array) & (array > 0)):
        raise InvalidArgumentError(
            f"duration must be positive and finite, got {array[~(np.isfinite(array) & (array > 0))][0]!r}",
            "duration")
    return array


def _target_value(name: str, value):
    kind = type(value)
    if kind is float or kind is int:  # (before the attribute look-up, which fails slowly)
        number = _validation.real(name, value)  # an int beyond the float range is inf
        if not math.isfinite(number):
            raise InvalidArgumentError(f"{name} must be finite, got {number!r}", name)
        return number
    if getattr(value, "_reachplan_boundary_entry", False):
        raise InvalidArgumentError(
            f"{name} must be a number or an array of numbers, got {value!r}", name)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        number = float(value)
        if not math.isfinite(number):
            raise InvalidArgumentError(f"{name} must be finite, got {number!r}", name)
        return number
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ArgumentTypeError(
            f"{name} must be a number or an array of numbers, got {value!r}", name) from error
    if not np.all(np.isfinite(array)):
        raise InvalidArgumentError(f"{name} must be finite, got {value!r}", name)
    if array.ndim == 0:
        return float(array)
    array.setflags(write=False)
    return array


class Weighted:
    """A soft boundary entry: the penalty ``1/2 weight (x^(i) - target)^2`` (eq. 26).

    Build it with :func:`weighted`. Immutable. Exactly one of :attr:`weight` (physical) and
    :attr:`normalized_weight` (dimensionless ``wbar``) is set; the other is ``None``.
    :attr:`target` and the weight are floats, or read-only arrays (per axis in
    :func:`~reachplan.minimum_effort`, per plan in :func:`plan_batch`).
    """

    __slots__ = ("_target", "_weight", "_normalized_weight")
    _reachplan_boundary_entry = True

    def __init__(self, target, weight=None, *, normalized_weight=None):
        if (weight is None) == (normalized_weight is None):
            raise InvalidArgumentError(
                "weighted() needs exactly one of weight (physical) and normalized_weight (wbar), "
                f"got weight={weight!r}, normalized_weight={normalized_weight!r}", "weight")
        set_ = object.__setattr__
        set_(self, "_target", _target_value("target", target))
        set_(self, "_weight", None if weight is None else _weight_value("weight", weight))
        set_(self, "_normalized_weight", None if normalized_weight is None
             else _weight_value("normalized_weight", normalized_weight))

    def __setattr__(self, name, value):
        raise AttributeError(f"Weighted objects are immutable; cannot set {name!r}")

    @property
    def target(self):
        """Desired value of the derivative (unit m/s**i)."""
        return self._target

    @property
    def weight(self):
        """Physical weight, or None when given as :attr:`normalized_weight`."""
        return self._weight

    @property
    def normalized_weight(self):
        """Normalised weight ``wbar``, or None when given as a physical :attr:`weight`."""
        return self._normalized_weight

    def normalized(self, order, derivative, duration):
        """The normalised weight ``wbar`` for this entry (see :func:`normalize_weight`)."""
        if self._normalized_weight is not None:
            _order_and_derivative(order, derivative)
            _durations(duration)
            return self._normalized_weight
        return normalize_weight(self._weight, order=order, derivative=derivative, duration=duration)

    def physical(self, order, derivative, duration):
        """The physical weight for this entry (see :func:`physical_weight`)."""
        if self._weight is not None:
            _order_and_derivative(order, derivative)
            _durations(duration)
            return self._weight
        return physical_weight(self._normalized_weight, order=order, derivative=derivative,
                               duration=duration)

    def _key(self):
        def frozen(v):
            return tuple(v.tolist()) if isinstance(v, np.ndarray) else v
        return (frozen(self._target), frozen(self._weight), frozen(self._normalized_weight))

    def __eq__(self, other):
        return isinstance(other, Weighted) and self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def __repr__(self) -> str:
        def show(v):
            return repr(v.tolist()) if isinstance(v, np.ndarray) else repr(v)
        if self._weight is not None:
            return f"reachplan.weighted({show(self._target)}, {show(self._weight)})"
        return (f"reachplan.weighted({show(self._target)}, "
                f"normalized_weight={show(self._normalized_weight)})")

    def __reduce__(self):
        return (_rebuild_weighted, (self._target, self._weight, self._normalized_weight))


def _rebuild_weighted(target, weight, normalized_weight):
    return Weighted(target, weight, normalized_weight=normalized_weight)


def weighted(target, weight=None, *, normalized_weight=None) -> Weighted:
    """A soft boundary entry for :func:`~reachplan.minimum_effort` (criterion 26).

    Parameters
    ----------
    target : float or array_like
        Desired value of the entry's derivative (m/s**i); per axis for multi-axis movements
        (per plan in :func:`plan_batch`).
    weight : float, optional
        Physical weight >= 0 (see :func:`normalize_weight` for its units); 0 is natural and
        ``math.inf`` is fixed.
    normalized_weight : float, optional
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


class WeightedState:
    """A matrix weight over several derivative orders at one end (Sec. III, comment 1).

    Penalty ``1/2 (x_S - targets)^T W (x_S - targets)`` with ``x_S`` the derivatives of the
    orders :attr:`orders` at that end. Build it with :func:`weighted_state`; pass it as
    ``initial=`` or ``final=`` of :func:`~reachplan.minimum_effort`. Derivative orders
    1..n-1 not listed are natural; the position (order 0) is still governed by ``start`` /
    ``end`` (a listed order 0 adds this penalty to it, so ``start=natural`` lets the matrix
    alone control it).
    """

    __slots__ = ("_targets", "_weight_matrix", "_normalized", "_orders")
    _reachplan_boundary_entry = True

    def __init__(self, targets, weight_matrix, orders, normalized):
        set_ = object.__setattr__
        targets_array = np.array(targets, dtype=float) if not getattr(
            targets, "_reachplan_boundary_entry", False) else None
        if targets_array is None or targets_array.ndim not in (1, 2) or targets_array.size == 0:
            raise InvalidArgumentError(
                f"targets must be a non-empty 1-D array (one value per order) or a 2-D array "
                f"(orders, axes), got {targets!r}", "targets")
        if not np.all(np.isfinite(targets_array)):
            raise InvalidArgumentError(f"targets must be finite, got {targets!r}", "targets")
        k = targets_array.shape[0]
        if orders is None:
            orders = tuple(range(1, k + 1))
        else:
            orders = tuple(_validation.integer("orders", o, minimum=0) for o in orders)
        if len(orders) != k or len(set(orders)) != k:
            raise InvalidArgumentError(
                f"orders must list {k} distinct derivative orders (one per target), got {orders!r}",
                "orders")
        try:
            matrix = np.array(weight_matrix, dtype=float)
        except (TypeError, ValueError) as error:
            raise ArgumentTypeError(
                f"weight_matrix must be a {k} x {k} array of numbers, got {weight_matrix!r}",
                "weight_matrix") from error
        if matrix.shape != (k, k):
            raise InvalidArgumentError(
                f"weight_matrix must be a {k} x {k} matrix (one row and column per order "
                f"{orders}), got shape {matrix.shape}", "weight_matrix")
        if not np.all(np.isfinite(matrix)):
            raise InvalidArgumentError(f"weight_matrix must be finite, got {matrix.tolist()!r}",
                                       "weight_matrix")
        scale = float(np.max(np.abs(matrix))) if matrix.size else 0.0
        if np.max(np.abs(matrix - matrix.T)) > 1e-12 * scale:
            raise InvalidArgumentError(
                f"weight_matrix must be symmetric, got {matrix.tolist()!r}", "weight_matrix")
        eigenvalues = np.linalg.eigvalsh(0.5 * (matrix + matrix.T))
        if eigenvalues.min() < -1e-12 * max(abs(eigenvalues).max(), 0.0):
            raise InvalidArgumentError(
                f"weight_matrix must be positive semi-definite, got eigenvalue "
                f"{eigenvalues.min():.3e} in {matrix.tolist()!r}", "weight_matrix")
        targets_array.setflags(write=False)
        matrix.setflags(write=False)
        set_(self, "_targets", targets_array)
        set_(self, "_weight_matrix", matrix)
        set_(self, "_orders", orders)
        set_(self, "_normalized", bool(normalized))

    def __setattr__(self, name, value):
        raise AttributeError(f"WeightedState objects are immutable; cannot set {name!r}")

    @property
    def targets(self) -> np.ndarray:
        """Targets, shape (k,) or (k, dims), read-only."""
        return self._targets

    @property
    def weight_matrix(self) -> np.ndarray:
        """The weight matrix as given (physical, or normalised if :attr:`is_normalized`)."""
        return self._weight_matrix

    @property
    def orders(self) -> tuple:
        """Derivative orders of the rows/columns (0 = position)."""
        return self._orders

    @property
    def is_normalized(self) -> bool:
        """Whether :attr:`weight_matrix` is the normalised ``Wbar``."""
        return self._normalized

    def normalized(self, order, duration) -> np.ndarray:
        """``Wbar_ij = W_ij T^(2n-1-i-j)``, the dimensionless matrix."""
        order = _validation.integer("order", order, minimum=1)
        duration = _validation.positive("duration", duration)
        if self._normalized:
            return self._weight_matrix
        o = np.asarray(self._orders)
        return self._weight_matrix * duration ** (2 * order - 1 - o[:, None] - o[None, :])

    def physical(self, order, duration) -> np.ndarray:
        """``W_ij = Wbar_ij T^(i+j+1-2n)``, the physical matrix."""
        order = _validation.integer("order", order, minimum=1)
        duration = _validation.positive("duration", duration)
        if not self._normalized:
            return self._weight_matrix
        o = np.asarray(self._orders)
        return self._weight_matrix * duration ** -(2 * order - 1 - o[:, None] - o[None, :])

    def __eq__(self, other):
        return (isinstance(other, WeightedState) and self._orders == other._orders
                and self._normalized == other._normalized
                and np.array_equal(self._targets, other._targets)
                and np.array_equal(self._weight_matrix, other._weight_matrix))

    __hash__ = None

    def __repr__(self) -> str:
        key = "normalized_weight_matrix" if self._normalized else "weight_matrix"
        return (f"reachplan.weighted_state({self._targets.tolist()!r}, "
                f"{key}={self._weight_matrix.tolist()!r}, orders={self._orders!r})")


def weighted_state(targets, weight_matrix=None, *, orders=None, normalized_weight_matrix=None):
    """A matrix-weighted end state for ``initial=`` / ``final=`` (Sec. III, comment 1).

    Parameters
    ----------
    targets : array_like, shape (k,) or (k, dims)
        Desired values of the derivatives of ``orders`` (m/s**i), per axis optionally.
    weight_matrix : array_like, shape (k, k), optional
        Symmetric positive semi-definite physical weight ``W`` (entry ``ij`` in the units that
        make ``W_ij x^(i) x^(j)`` an effort, i.e. scaling like ``T^(i+j+1-2n)``).
    orders : sequence of int, optional
        Derivative orders of the rows (0 = position). Default ``1, ..., k`` (velocity, ...).
    normalized_weight_matrix : array_like, shape (k, k), optional
        The dimensionless ``Wbar_ij = W_ij T^(2n-1-i-j)`` instead of ``weight_matrix``.

    Exactly one of the two matrices must be given. The penalty is
    ``1/2 (x_S - targets)^T W (x_S - targets)``, the same matrix on every axis.
    """
    if (weight_matrix is None) == (normalized_weight_matrix is None):
        raise InvalidArgumentError(
            "weighted_state() needs exactly one of weight_matrix and normalized_weight_matrix",
            "weight_matrix")
    if weight_matrix is not None:
        return WeightedState(targets, weight_matrix, orders, False)
    return WeightedState(targets, normalized_weight_matrix, orders, True)


def is_boundary_entry(value) -> bool:
    """Whether ``value`` is :data:`natural`, a :class:`Weighted` or a :class:`WeightedState`."""
    return getattr(value, "_reachplan_boundary_entry", False) is True


_BOUNDARY_TYPES = frozenset()  # filled below, once the classes exist


def uses_boundary_conditions(start, end, initial, final) -> bool:
    """Whether some entry is not a plain number (then :func:`plan` solves it)."""
    types = _BOUNDARY_TYPES
    if type(start) in types or type(end) in types:
        return True
    for value in (initial, final):
        if value is None:
            continue
        if type(value) in types:
            return True
        if type(value) is list or type(value) is tuple:
            for v in value:
                if type(v) in types:
                    return True
    return False


_BOUNDARY_TYPES = frozenset((_Natural, Weighted, WeightedState))

# ------------------------------------------------------------------------------ trajectories
class BoundaryTrajectory(Trajectory):
    """A :class:`~reachplan.Trajectory` planned with natural or weighted boundary conditions.

    Adds :attr:`boundary_weights` (the normalised weights), :attr:`formulation` and
    :attr:`condition` (the numerical method used and its condition estimate).
    """

    __slots__ = ("_boundary_weights", "_formulation", "_condition")

    def __new__(cls, core, *, scalar, model, parameters, criterion, boundary_weights,
                formulation, condition):
        # The compiled base class takes the trajectory and its description; the boundary
        # data lives in this class's slots (set in __init__).
        return Trajectory.__new__(cls, core, scalar=scalar, model=model, parameters=parameters,
                                  criterion=criterion)

    def __init__(self, core, *, scalar, model, parameters, criterion, boundary_weights,
                 formulation, condition):
        set_ = object.__setattr__
        set_(self, "_boundary_weights", boundary_weights)
        set_(self, "_formulation", formulation)
        set_(self, "_condition", condition)

    @property
    def boundary_weights(self) -> Mapping[str, Any]:
        """Normalised weights ``wbar_i = w_i T^(2n-1-2i)`` by entry name (``"start"``,
        ``"initial[1]"``, ``"final[0]"``, ...; ``"initial.weight_matrix"`` for a matrix
        weight, ``Wbar_ij = W_ij T^(2n-1-i-j)``). Only soft (weighted) entries appear; inf
        means the entry was weighted as fixed. Read-only."""
        return MappingProxyType(self._boundary_weights)

    @property
    def formulation(self) -> str:
        """``"hermite"`` (boundary derivatives as unknowns) or ``"control"`` (start state and
        Legendre coefficients of the control as unknowns)."""
        return self._formulation

    @property
    def condition(self) -> float:
        """Condition estimate of the least-squares problem that was solved (<= CONDITION_LIMIT)."""
        return self._condition


# The compiled fast path of minimum_effort (crates/reachplan-python/src/boundary.rs) plans 1-D
# calls whose entries are plain numbers, natural and scalar Weighted objects itself, exactly as
# plan() below does, and instantiates this class.
_core._set_boundary_classes(natural, Weighted, BoundaryTrajectory)


def _entry_name(side: int, i: int) -> str:
    if i == 0:
        return "start" if side == 0 else "end"
    return f"{'initial' if side == 0 else 'final'}[{i - 1}]"


def _axes_of(value, name: str) -> int | None:
    """The number of axes a boundary entry implies (None if it implies nothing)."""
    kind = type(value)
    if kind is float or kind is int or value is natural or value is None:
        return None
    if isinstance(value, Weighted):
        return None if isinstance(value.target, float) else int(np.size(value.target))
    values, scalar = _validation.position(name, value)
    return None if scalar else len(values)


def _entry(name: str, value, dims: int, order: int, derivative: int, duration: float):
    """(kind, physical weight, values per axis, normalised weight or None)."""
    kind = type(value)
    if kind is float or kind is int:
        number = _validation.real(name, value)  # an int beyond the float range is inf
        if not math.isfinite(number):
            raise InvalidArgumentError(f"{name} must be finite, got {number!r}", name)
        return _FIXED, 0.0, [number] * dims, None
    if value is natural:
        return _NATURAL, 0.0, [0.0] * dims, None
    if kind is Weighted and type(value._target) is float and (
            type(value._weight) is float or type(value._normalized_weight) is float):
        # Scalar fast path (duration already validated): wbar = w T^(2n-1-2i).
        exponent = _exponent(order, derivative)
        if value._weight is not None:
            weight = value._weight
            wbar = weight if weight == 0.0 or weight == math.inf else weight * duration**exponent
        else:
            wbar = value._normalized_weight
            weight = wbar if wbar == 0.0 or wbar == math.inf else wbar * duration**-exponent
        return _WEIGHTED, weight, [value._target] * dims, wbar
    if isinstance(value, Weighted):
        if isinstance(value.weight, np.ndarray) or isinstance(value.normalized_weight, np.ndarray):
            raise InvalidArgumentError(
                f"{name} must have a scalar weight in minimum_effort (arrays of weights are for "
                f"plan_batch), got {value!r}", name)
        target = value.target
        if isinstance(target, float):
            targets = [target] * dims
        else:
            targets = _validation.boundary_vector(f"{name}.target", target, dims)
        weight = value.physical(order, derivative, duration)
        return _WEIGHTED, float(weight), targets, value.normalized(order, derivative, duration)
    if isinstance(value, WeightedState):
        raise InvalidArgumentError(
            f"{name} must be a number, natural or weighted(...), got {value!r}: a weighted_state "
            f"replaces the whole initial= or final= list", name)
    return _FIXED, 0.0, _validation.boundary_vector(name, value, dims), None


_ENTRY_NAMES = {}


def _entry_names(n: int):
    """Entry names per side for order n: (["start", "initial[0]", ...], ["end", ...])."""
    names = _ENTRY_NAMES.get(n)
    if names is None:
        names = ([_entry_name(0, i) for i in range(n)], [_entry_name(1, i) for i in range(n)])
        _ENTRY_NAMES[n] = names
    return names


_FLOAT_INT_LIMIT = 2**1023  # ints of smaller magnitude convert to float without overflow


def _scalar_lane(start, end, initial, final, n, duration):
    """Flat (kinds, weights, values, normalised weights) for a 1-D problem whose entries are
    plain numbers, natural or scalar weighted entries; None otherwise (general path)."""
    kinds, weights, values, normalized = [], [], [], {}
    for side, (position, state) in enumerate(((start, initial), (end, final))):
        if state is None:
            entries = ()
        elif type(state) is list or type(state) is tuple:
            entries = state
            if len(entries) > n - 1:
                return None
        else:
            return None
        for i in range(n):
            value = position if i == 0 else (entries[i - 1] if i <= len(entries) else 0.0)
            kind = type(value)
            if kind is float or kind is int:
                if kind is int and not -_FLOAT_INT_LIMIT < value < _FLOAT_INT_LIMIT:
                    return None  # beyond the float range: _entry reports it
                kinds.append(_FIXED)
                weights.append(0.0)
                values.append(float(value))
            elif value is natural:
                kinds.append(_NATURAL)
                weights.append(0.0)
                values.append(0.0)
            elif kind is Weighted and type(value._target) is float:
                exponent = 2 * n - 1 - 2 * i
                if type(value._weight) is float:
                    weight = value._weight
                    wbar = weight if weight == 0.0 or weight == math.inf else weight * duration**exponent
                elif type(value._normalized_weight) is float:
                    wbar = value._normalized_weight
                    weight = wbar if wbar == 0.0 or wbar == math.inf else wbar * duration**-exponent
                else:
                    return None
                kinds.append(_WEIGHTED)
                weights.append(weight)
                values.append(value._target)
                normalized[_entry_name(side, i)] = wbar
            else:
                return None
    return kinds, weights, values, normalized


def _integer_order(order) -> int:
    if type(order) is not int:
        if isinstance(order, float) and order.is_integer():
            order = int(order)
        elif isinstance(order, numbers.Integral) and not isinstance(order, bool):
            order = int(order)
        else:
            raise InvalidArgumentError(
                f"order must be an integer for natural or weighted boundary conditions, got "
                f"{order!r}", "order")
    if not 1 <= order <= _core.MAX_ORDER:
        raise InvalidArgumentError(f"order must be an integer from 1 to {_core.MAX_ORDER}, got {order!r}",
                                   "order")
    return order


def plan(start, end, duration, *, order, initial, final, start_time, parameters) -> BoundaryTrajectory:
    """Solve :func:`~reachplan.minimum_effort` with natural/weighted entries (internal entry
    point; call ``minimum_effort``)."""
    duration = _validation.positive("duration", duration)
    start_time = _validation.finite("start_time", start_time)
    n = _integer_order(order)
    lane = _scalar_lane(start, end, initial, final, n, duration)
    if lane is not None:
        kinds, weights, values, normalized = lane
        core, formulation, condition = _core.boundary_plan_scalar(n, start_time, duration, kinds,
                                                                  weights, values)
        return BoundaryTrajectory(core, scalar=True, model="minimum_effort",
                                  parameters=parameters, criterion=_criterion(n),
                                  boundary_weights=normalized, formulation=formulation,
                                  condition=condition)
    names = _entry_names(n)
    # Rows of entries per end: order 0 from start/end, orders 1..n-1 from initial/final.
    ends = []
    matrices = []
    for side, (position, state) in enumerate(((start, initial), (end, final))):
        state_name = "initial" if side == 0 else "final"
        matrix = None
        if state is None:
            entries = [0.0] * (n - 1)
        elif type(state) is WeightedState:
            for o in state.orders:
                if o >= n:
                    raise InvalidArgumentError(
                        f"{state_name}.orders must be derivative orders from 0 to order - 1 = "
                        f"{n - 1}, got {state.orders!r}", f"{state_name}.orders")
            matrix = state
            entries = [natural] * (n - 1)
        else:
            if isinstance(state, (str, bytes)) or not hasattr(state, "__len__"):
                state = [state]
            entries = list(state)
            if len(entries) > n - 1:
                raise InvalidArgumentError(
                    f"{state_name} must give at most order - 1 = {n - 1} derivatives "
                    f"(1..{n - 1}), got {len(entries)}", state_name)
            entries.extend([0.0] * (n - 1 - len(entries)))
        ends.append([position] + entries)
        matrices.append(matrix)
    dims = None
    for side in range(2):
        for i, value in enumerate(ends[side]):
            kind = type(value)
            if kind is float or kind is int or value is natural:
                continue
            axes = _axes_of(value, names[side][i])
            if axes is not None:
                dims = axes if dims is None else dims
                if axes != dims and axes != 1:
                    raise InvalidArgumentError(
                        f"{names[side][i]} must have one value per axis ({dims}), got {axes}",
                        names[side][i])
    for matrix in matrices:
        if matrix is not None and matrix.targets.ndim == 2:
            dims = matrix.targets.shape[1] if dims is None else dims
    scalar = dims is None
    if dims is None:
        dims = 1
    kinds, weights, values, normalized = ([], []), ([], []), ([], []), {}
    for side in range(2):
        side_kinds, side_weights, side_values = kinds[side], weights[side], values[side]
        for i, value in enumerate(ends[side]):
            kind, weight, vals, wbar = _entry(names[side][i], value, dims, n, i, duration)
            side_kinds.append(kind)
            side_weights.append(weight)
            side_values.append(vals)
            if wbar is not None:
                normalized[names[side][i]] = wbar
    core_matrices = [None, None]
    for side, matrix in enumerate(matrices):
        if matrix is None:
            continue
        state_name = "initial" if side == 0 else "final"
        targets = matrix.targets
        if targets.ndim == 1:
            targets = np.repeat(targets[:, None], dims, axis=1)
        elif targets.shape[1] != dims:
            raise InvalidArgumentError(
                f"{state_name}.targets must have one column per axis ({dims}), got shape "
                f"{targets.shape}", f"{state_name}.targets")
        physical = matrix.physical(n, duration)
        core_matrices[side] = (list(matrix.orders), physical.tolist(), targets.tolist())
        normalized[f"{state_name}.weight_matrix"] = _readonly(matrix.normalized(n, duration))
    core, formulation, condition = _core.boundary_plan(
        n, start_time, duration, kinds[0], weights[0], values[0], kinds[1], weights[1], values[1],
        core_matrices[0], core_matrices[1])
    return BoundaryTrajectory(core, scalar=scalar, model="minimum_effort", parameters=parameters,
                              criterion=_criterion(n), boundary_weights=normalized,
                              formulation=formulation, condition=condition)


def _criterion(n: int) -> str:
    return (f"1/2 int_0^T (d^{n} x / dt^{n})^2 dt + 1/2 sum of the boundary penalties "
            f"w_i (x^(i) - target_i)^2 (eq. 26)")


def _readonly(array) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


# ------------------------------------------------------------------------------ batch
class BoundaryBatch:
    """Many 1-D movements planned at once by :func:`plan_batch` (immutable).

    Attributes
    ----------
    order : int
    coefficients : numpy.ndarray, shape (plans, 2 order)
        Bernstein coefficients of each position profile over normalised time
        ``s = (t - start_time) / duration`` in [0, 1] (position units).
    duration, start_time, cost, condition : numpy.ndarray, shape (plans,)
        Movement times (s), start times (s), criterion (26) in physical units, condition
        estimates.
    boundary_weights : mapping
        Normalised weights per weighted entry name, arrays of shape (plans,).
    """

    __slots__ = ("_order", "_coefficients", "_duration", "_start_time", "_cost", "_condition",
                 "_boundary_weights", "_arguments")

    def __init__(self, order, coefficients, duration, start_time, cost, condition,
                 boundary_weights, arguments):
        set_ = object.__setattr__
        for name, value in (("_coefficients", coefficients), ("_duration", duration),
                            ("_start_time", start_time), ("_cost", cost),
                            ("_condition", condition)):
            value.setflags(write=False)
            set_(self, name, value)
        set_(self, "_order", order)
        set_(self, "_boundary_weights", boundary_weights)
        set_(self, "_arguments", arguments)

    def __setattr__(self, name, value):
        raise AttributeError(f"BoundaryBatch objects are immutable; cannot set {name!r}")

    order = property(lambda self: self._order)
    coefficients = property(lambda self: self._coefficients)
    duration = property(lambda self: self._duration)
    start_time = property(lambda self: self._start_time)
    cost = property(lambda self: self._cost)
    condition = property(lambda self: self._condition)
    boundary_weights = property(lambda self: self._boundary_weights)

    def __len__(self) -> int:
        return self._coefficients.shape[0]

    def evaluate(self, fraction, nu: int = 0) -> np.ndarray:
        """The ``nu``-th time derivative of every plan at normalised times ``fraction`` in
        [0, 1] (1-D array of K values): shape ``(plans, K)``, unit m/s**nu."""
        nu = _validation.integer("nu", nu, minimum=0)
        s = np.ascontiguousarray(np.atleast_1d(np.asarray(fraction, dtype=float)))
        if s.ndim != 1:
            raise InvalidArgumentError(f"fraction must be a 1-D array, got shape {s.shape}",
                                       "fraction")
        return _core.boundary_evaluate_batch(self._coefficients, self._duration, s, nu)

    def parameters(self, index: int) -> dict:
        """Keyword arguments of :func:`~reachplan.minimum_effort` for plan ``index``."""
        index = _validation.integer("index", index)
        if not -len(self) <= index < len(self):
            raise InvalidArgumentError(f"index must be in [-{len(self)}, {len(self)}), got {index}",
                                       "index")
        start, end, duration, start_time, initial, final = self._arguments

        def pick(value):
            if value is natural:
                return value
            if isinstance(value, Weighted):
                target = value.target if isinstance(value.target, float) else float(value.target[index])
                if value.weight is not None:
                    w = value.weight if isinstance(value.weight, float) else float(value.weight[index])
                    return Weighted(target, w)
                w = value.normalized_weight
                return Weighted(target, normalized_weight=w if isinstance(w, float) else float(w[index]))
            return float(np.broadcast_to(value, (len(self),))[index])

        return {"start": pick(start), "end": pick(end), "duration": float(self._duration[index]),
                "order": self._order, "initial": [pick(v) for v in initial],
                "final": [pick(v) for v in final],
                "start_time": float(self._start_time[index])}

    def trajectory(self, index: int) -> Trajectory:
        """Plan ``index`` as a :class:`~reachplan.Trajectory` (re-planned by
        :func:`~reachplan.minimum_effort` from :meth:`parameters`)."""
        from .minimum_effort import minimum_effort

        return minimum_effort(**self.parameters(index))

    def __repr__(self) -> str:
        return f"<BoundaryBatch of {len(self)} plans, order {self._order}>"


def _batch_array(name, value, count):
    array = np.asarray(value, dtype=float)
    if array.ndim > 1 or (array.ndim == 1 and array.size != count):
        raise InvalidArgumentError(
            f"{name} must be a scalar or an array of one value per plan ({count}), got shape "
            f"{array.shape}", name)
    return np.ascontiguousarray(np.broadcast_to(array, (count,)), dtype=float)


def _batch_values(name, value, count):
    """Like :func:`_batch_array`, but a scalar stays one value (the core broadcasts it to every
    plan), so that no array of ``count`` copies is made."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return array.reshape(1)
    return _batch_array(name, array, count)


_ZERO = np.zeros(1)
_ZERO.setflags(write=False)


def plan_batch(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0):
    """Plan many 1-D movements of one boundary-condition structure at once (Rust core).

    Parameters
    ----------
    start, end : float, array_like of shape (plans,), natural or weighted
        Start and end positions (m): numbers/arrays (fixed, per plan), :data:`natural` or
        :func:`weighted` with targets and weights that are scalars or arrays of shape (plans,).
    duration : float or array_like of shape (plans,)
        Movement times T > 0, s. The number of plans is the longest array among the inputs.
    order : int
        Order n of the criterion (default 3, jerk).
    initial, final : sequence, optional
        Derivatives 1..n-1 at the two ends, each entry like ``start``; omitted trailing
        entries are 0 (fixed); ``None`` = at rest. (Matrix weights are not supported here.)
    start_time : float or array_like, optional

    Returns
    -------
    BoundaryBatch
        Bernstein coefficients, costs and condition estimates of every plan.

    Examples
    --------
    The weighted-acceleration family of eq. 30 for 1000 distances and durations:

    >>> import numpy as np, reachplan as rp
    >>> L, T, w = np.linspace(0.1, 0.5, 1000), np.linspace(0.3, 0.8, 1000), 40.0
    >>> batch = rp.plan_batch(0.0, L, T, order=3, initial=[0.0, rp.weighted(0.0, w)],
    ...                       final=[0.0, rp.weighted(0.0, w)])
    >>> batch.coefficients.shape
    (1000, 6)
    """
    order = _validation.integer("order", order, minimum=1)
    n = order
    if n > _core.MAX_ORDER:
        raise InvalidArgumentError(f"order must be an integer from 1 to {_core.MAX_ORDER}, got {n}",
                                   "order")
    rows = []
    for value, state, name in ((start, initial, "initial"), (end, final, "final")):
        if state is None:
            entries = []
        elif isinstance(state, WeightedState):
            raise InvalidArgumentError(
                f"{name} must be a list of entries in plan_batch (weighted_state is supported by "
                f"minimum_effort only), got {state!r}", name)
        else:
            if isinstance(state, (str, bytes)) or not hasattr(state, "__len__") or \
                    isinstance(state, np.ndarray):
                state = [state]
            entries = list(state)
        if len(entries) > n - 1:
            raise InvalidArgumentError(
                f"{name} must give at most order - 1 = {n - 1} derivatives, got {len(entries)}",
                name)
        rows.append([value] + entries + [0.0] * (n - 1 - len(entries)))
    count = 1
    for candidate in [duration, start_time] + rows[0] + rows[1]:
        parts = [candidate.target, candidate.weight, candidate.normalized_weight] \
            if isinstance(candidate, Weighted) else [candidate]
        for p in parts:
            if p is not None and p is not natural and np.ndim(p) == 1:
                count = max(count, np.size(p))
    durations = _batch_array("duration", duration, count)
    if not np.all(np.isfinite(durations) & (durations > 0)):
        bad = durations[~(np.isfinite(durations) & (durations > 0))][0]
        raise InvalidArgumentError(f"duration must be positive and finite, got {bad!r}", "duration")
    start_times = _batch_array("start_time", start_time, count)
    kinds, values, weights, normalized = [], [], [], {}
    for side in range(2):
        side_kinds, side_values, side_weights = [], [], []
        for i, value in enumerate(rows[side]):
            name = _entry_name(side, i)
            if value is natural:
                side_kinds.append(_NATURAL)
                side_values.append(_ZERO)
                side_weights.append(_ZERO)
            elif isinstance(value, Weighted):
                side_kinds.append(_WEIGHTED)
                side_values.append(_batch_values(f"{name}.target", value.target, count))
                w = value.physical(n, i, durations)
                side_weights.append(_batch_values(f"{name}.weight", w, count))
                normalized[name] = _readonly(np.broadcast_to(value.normalized(n, i, durations), (count,)))
            elif isinstance(value, WeightedState):
                raise InvalidArgumentError(f"{name} must be a number, natural or weighted, got {value!r}",
                                           name)
            else:
                if getattr(value, "_reachplan_boundary_entry", False):
                    raise InvalidArgumentError(f"{name} must be a number, got {value!r}", name)
                try:
                    array = _batch_values(name, value, count)
                except (TypeError, ValueError) as error:
                    if isinstance(error, InvalidArgumentError):
                        raise
                    raise ArgumentTypeError(f"{name} must be a number or an array of numbers, got "
                                            f"{value!r}", name) from error
                if not np.all(np.isfinite(array)):
                    raise InvalidArgumentError(f"{name} must be finite, got {value!r}", name)
                side_kinds.append(_FIXED)
                side_values.append(array)
                side_weights.append(_ZERO)
        kinds.append(side_kinds)
        values.append(side_values)
        weights.append(side_weights)
    coefficients, cost, condition = _core.boundary_plan_batch(
        n, kinds[0], kinds[1], durations, values[0], values[1], weights[0], weights[1])
    arguments = (start, end, durations, start_times, rows[0][1:], rows[1][1:])
    return BoundaryBatch(n, coefficients, durations, start_times, cost, condition, normalized,
                         arguments)
