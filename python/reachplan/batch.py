"""Many 1-D weighted-boundary movements planned at once (paper Section III, in bulk)."""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from . import _core
from .boundary import Weighted, natural
from .exceptions import ArgumentTypeError, InvalidArgumentError

__all__ = ["BoundaryBatch", "plan_batch"]


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


class BoundaryBatch:
    """Many 1-D movements planned at once by :func:`plan_batch` (immutable).

    Calling it, ``batch(t, nu=0)``, evaluates the ``nu``-th time derivative of every plan at
    the times ``t`` (s, absolute; a scalar or a 1-D array of K times), with the convention of
    every trajectory (the boundary state outside each plan's movement, NaN at NaN times):
    shape ``(plans, K)``, unit m/s**nu.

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

    __slots__ = ("_core", "_arguments")

    def __init__(self, core, arguments: dict):
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_arguments", arguments)

    def __setattr__(self, name, value):
        raise AttributeError(f"BoundaryBatch objects are immutable; cannot set {name!r}")

    def __reduce__(self):
        return (_rebuild, (self._arguments,))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

    order = property(lambda self: self._core.order)
    coefficients = property(lambda self: _readonly(self._core.coefficients))
    duration = property(lambda self: _readonly(self._core.duration))
    start_time = property(lambda self: _readonly(self._core.start_time))
    cost = property(lambda self: _readonly(self._core.cost))
    condition = property(lambda self: _readonly(self._core.condition))

    @property
    def boundary_weights(self):
        return MappingProxyType({name: _readonly(values)
                                 for name, values in self._core.boundary_weights})

    def __len__(self) -> int:
        return self._core.plans

    def __call__(self, t, nu=0) -> np.ndarray:
        times = _core.as_real_array("t", t)
        if times.ndim > 1:
            raise InvalidArgumentError(
                f"t must be a scalar or a 1-D array of times, got shape {times.shape}", "t")
        return self._core.evaluate(np.atleast_1d(times), nu)

    def parameters(self, index: int) -> dict:
        """Keyword arguments of :func:`~reachplan.minimum_effort` for plan ``index``."""
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            raise ArgumentTypeError(f"index must be an integer, got {index!r}", "index")
        count = len(self)
        if not -count <= index < count:
            raise InvalidArgumentError(f"index must be in [-{count}, {count}), got {index}",
                                       "index")
        index = int(index) % count

        def pick(value):
            if value is natural:
                return value
            if isinstance(value, Weighted):
                target = float(np.broadcast_to(value.target, (count,))[index])
                if value.weight is not None:
                    return Weighted(target, float(np.broadcast_to(value.weight, (count,))[index]))
                return Weighted(target, normalized_weight=float(
                    np.broadcast_to(value.normalized_weight, (count,))[index]))
            return float(np.broadcast_to(np.asarray(value, dtype=float), (count,))[index])

        arguments = self._arguments
        duration, start_time = self._core.duration, self._core.start_time
        return {"start": pick(arguments["start"]), "end": pick(arguments["end"]),
                "duration": float(duration[index]), "order": self.order,
                "initial": [pick(v) for v in arguments["initial"]],
                "final": [pick(v) for v in arguments["final"]],
                "start_time": float(start_time[index])}

    def trajectory(self, index: int):
        """Plan ``index`` as a :class:`~reachplan.Trajectory` (re-planned by
        :func:`~reachplan.minimum_effort` from :meth:`parameters`)."""
        from .minimum_effort import minimum_effort

        return minimum_effort(**self.parameters(index))

    def __repr__(self) -> str:
        return f"<BoundaryBatch of {len(self)} plans, order {self.order}>"


def _rebuild(arguments: dict) -> BoundaryBatch:
    return plan_batch(**arguments)


def _entries(name: str, state) -> list:
    if state is None:
        return []
    if isinstance(state, (list, tuple)):
        return list(state)
    if isinstance(state, (str, bytes, dict, set)) or isinstance(state, _core.WeightedState):
        raise ArgumentTypeError(
            f"{name} must be None or a list of entries (numbers, arrays, natural, weighted), got "
            f"{state!r}", name)
    return [state]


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
    initial_entries = _entries("initial", initial)
    final_entries = _entries("final", final)
    core = _core.plan_batch(order, duration, start_time, [start] + initial_entries,
                            [end] + final_entries)
    arguments = {"start": start, "end": end, "duration": duration, "order": order,
                 "initial": initial_entries, "final": final_entries, "start_time": start_time}
    return BoundaryBatch(core, arguments)
