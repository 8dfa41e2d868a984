"""Bounded-control minimum effort (paper Section IV, comment 3; Ben-Itzhak and Karniel).

``bounded_effort`` minimises ``J = 1/2 int_0^T (d^m x / dt^m)^2 dt`` (m = ``cost_order`` <
n = ``order``) for the n-th order integrator ``x^(n) = u`` with ``|u| <= max_control``, rest to
rest, for a given duration ``T >= T_min`` (T_min of eq. 42). With m = n - 1 this is the
generalised minimum-acceleration model of comment 3 (n = 3: minimum acceleration with bounded
jerk).

What the conjecture of comment 3 amounts to:

- At ``T = T_min`` it is trivially true for every n: the time-optimal control of the normal
  linear system is unique, so the feasible set is a single point, the bang-bang control of
  the minimum-time model, whatever the criterion. This case is returned exactly (the
  minimum-time profile), without a solver.
- For ``T > T_min`` it is false: the optimum has singular arcs on which u is a polynomial of
  degree n - 3 strictly inside the bounds (n = 3: jerk +U, then a constant -c, then +U).

Method: a convex quadratic program solved by Clarabel on an exact zero-order-hold
discretisation of the control (``intervals`` pieces): the state transition of the integrator
chain over each piece is exact, and so is the cost integral over each piece (closed-form
moments, no rectangle rule). The grid is uniform except that it contains the switchings of the
minimum-time control centred in [0, T] (so the discrete problem is feasible for every
``T >= T_min``). The interior-point solution fixes the active set (pieces at +-U); the exact
optimum of the discrete problem for that set is then one sparse KKT solve, checked (free
pieces inside the bounds, bound multipliers of the right sign) and corrected by primal-dual
active-set steps if needed (if no consistent set is found, Clarabel's solution is kept). A
minimum-norm change of the free pieces makes the end state exact, and the trajectory is rebuilt
from the control by exact (double-double) integration in the core. The remaining error is that
of the discretisation: O(1/intervals) in the control near the arc junctions,
O(1/intervals**2) in the cost.
"""

from __future__ import annotations

import math

import numpy as np

from . import _core, _validation
from .exceptions import IllConditionedError, InfeasibleError, InvalidArgumentError
from .trajectory import Trajectory

__all__ = ["bounded_effort", "MAX_ORDER"]


def _order(order) -> int:
    """An integer order >= 1 (an integral float such as 3.0 is accepted)."""
    if type(order) is int and 1 <= order:
        return order
    if isinstance(order, float) and order.is_integer() and order >= 1:
        return int(order)
    if isinstance(order, (float, np.floating)) and not float(order).is_integer():
        raise InvalidArgumentError(
            f"order must be an integer >= 1 (the minimum-time model has no fractional order), "
            f"got {order!r}", "order")
    return _validation.integer("order", order, minimum=1)


def _bounds(value, dims: int) -> list[float]:
    """max_control: a positive finite scalar (every axis) or one per axis."""
    if type(value) is float or type(value) is int:
        number = float(value)
        if not (math.isfinite(number) and number > 0.0):
            raise InvalidArgumentError(
                f"max_control must be positive and finite, got {number!r}", "max_control")
        return [number]
    values, scalar = _validation.position("max_control", value)
    if not scalar and len(values) != dims:
        raise InvalidArgumentError(
            f"max_control must be a scalar or have one bound per axis ({dims}), got "
            f"{len(values)} values", "max_control")
    for v in values:
        if not v > 0.0:
            shown = v if scalar else values
            raise InvalidArgumentError(
                f"max_control must be positive and finite, got {shown!r}", "max_control")
    return values




MAX_ORDER: int = 5
"""Largest order of :func:`bounded_effort`: every (order, cost_order) pair up to it is tested
(at 1.05, 1.5 and 3 T_min); from order 6 the QP (Hilbert-like per-piece Gram matrices,
chains of n integrators) defeats the interior-point method for some cost orders."""

_MAX_INTERVALS = 100_000
"""Largest number of control intervals (the QP has (order + 1) variables per interval)."""

_RELATIVE_GAP = 1e-12
"""|T / T_min - 1| below which T counts as the minimum time (the bang-bang answer)."""


def _grid(intervals: int, special: np.ndarray) -> np.ndarray:
    """A uniform grid of ``intervals`` pieces on [0, 1] that contains the ``special`` points:
    uniform points closer than a quarter piece to a special point are dropped."""
    uniform = np.linspace(0.0, 1.0, intervals + 1)
    inner = special[(special > 0.0) & (special < 1.0)]
    if inner.size:
        distance = np.min(np.abs(uniform[:, None] - inner[None, :]), axis=1)
        keep = distance >= 0.25 / intervals
        keep[0] = keep[-1] = True
        uniform = uniform[keep]
    grid = np.unique(np.concatenate([uniform, inner]))
    grid[0], grid[-1] = 0.0, 1.0
    return grid


def _cost_blocks(order: int, cost_order: int, h: np.ndarray):
    """The exact cost 1/2 int (x^(m))^2 dt over each piece as dense blocks.

    With the states z_k = (x, ..., x^(n-1)) at the breakpoints stacked as z_k[i] at index
    n k + i, piece k's cost is 1/2 w_k' H_k w_k over its local variables
    w_k = (z_k[m..n-1], z_(k+1)[n-1]) (the last gives u_k = (z_(k+1)[n-1] - z_k[n-1]) / h_k),
    with the exact moments Q_k[p, q] = h^(p+q+1) / ((p+q+1) p! q!). Returns ``H`` of shape
    (K, n-m+1, n-m+1) and the global indices ``local`` of shape (K, n-m+1).
    """
    n, m = order, cost_order
    K = h.size
    size = n - m + 1
    fact = np.array([math.factorial(k) for k in range(size)], dtype=float)
    exponent = np.add.outer(np.arange(size), np.arange(size)) + 1
    Q = h[:, None, None] ** exponent[None] / (exponent * np.outer(fact, fact))[None]
    G = np.zeros((K, size, size))
    for p in range(n - m):
        G[:, p, p] = 1.0
    G[:, n - m, n - m - 1] = -1.0 / h
    G[:, n - m, n - m] = 1.0 / h
    H = np.einsum("kpa,kpq,kqb->kab", G, Q, G)
    ks = np.arange(K)
    local = np.concatenate([np.stack([n * ks + m + p for p in range(n - m)], 1),
                            (n * (ks + 1) + n - 1)[:, None]], 1)
    return H, local


def _solve_axis(order: int, cost_order: int, bound: float, breakpoints: np.ndarray):
    """Normalised QP (T = 1, L = 1, |u| <= bound) on the pieces of ``breakpoints``; returns
    the control on each piece.

    Variables: the states z_k = (x, x', ..., x^(n-1)) at the breakpoints; the control is
    u_k = (z_(k+1)[n-1] - z_k[n-1]) / h_k (so the bound is |z_(k+1)[n-1] - z_k[n-1]| <= U h_k,
    a well-scaled form: a separate, weakly coupled u variable stalls the interior-point
    method). Equalities: the exact transition of the chain over each piece and the rest
    states at both ends. Cost: 1/2 sum_k w_k' Q_k w_k with w_k = (z_k[m..n-1], u_k) and the
    exact moments Q_k[p, q] = h^(p+q+1) / ((p+q+1) p! q!).
    """
    import clarabel
    from scipy import sparse
    from scipy.sparse.linalg import spsolve

    n, m = order, cost_order
    h = np.diff(breakpoints)
    K = h.size
    nv = n * (K + 1)
    ks = np.arange(K)
    fact = np.array([math.factorial(k) for k in range(2 * n + 2)], dtype=float)

    def index(k, i):
        return n * k + i

    H, local = _cost_blocks(n, m, h)
    size = n - m + 1
    rows = np.repeat(local[:, :, None], size, 2)
    cols = np.repeat(local[:, None, :], size, 1)
    upper = rows <= cols
    P = sparse.csc_matrix((H[upper], (rows[upper], cols[upper])), shape=(nv, nv))

    # Equalities: z_0 = 0, z_K = e_0, and for i < n-1 the exact transition
    # z_(k+1)[i] = sum_(j>=i) h^(j-i)/(j-i)! z_k[j] + h^(n-i)/(n-i)! u_k.
    R = [np.arange(n), n + np.arange(n)]
    C = [np.arange(n), index(K, np.arange(n))]
    V = [np.ones(n), np.ones(n)]
    first = 2 * n + (n - 1) * ks
    for i in range(n - 1):
        r = first + i
        R.append(r); C.append(index(ks + 1, i)); V.append(np.ones(K))
        for j in range(i, n):
            coefficient = -(h ** (j - i)) / fact[j - i]
            if j == n - 1:
                coefficient = coefficient + h ** (n - i - 1) / fact[n - i]
            R.append(r); C.append(index(ks, j)); V.append(coefficient)
        R.append(r); C.append(index(ks + 1, n - 1)); V.append(-(h ** (n - i - 1)) / fact[n - i])
    n_eq = 2 * n + (n - 1) * K
    b_eq = np.zeros(n_eq)
    b_eq[n] = 1.0
    A_eq = sparse.csc_matrix((np.concatenate(V), (np.concatenate(R), np.concatenate(C))),
                             shape=(n_eq, nv))
    # Bounds: +-(z_(k+1)[n-1] - z_k[n-1]) <= U h_k.
    D = sparse.csc_matrix((np.concatenate([np.ones(K), -np.ones(K)]),
                           (np.concatenate([ks, ks]),
                            np.concatenate([index(ks + 1, n - 1), index(ks, n - 1)]))),
                          shape=(K, nv))
    A = sparse.vstack([A_eq, D, -D]).tocsc()
    b = np.concatenate([b_eq, bound * h, bound * h])
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
    solver = clarabel.DefaultSolver(P, np.zeros(nv), A, b,
                                    [clarabel.ZeroConeT(n_eq), clarabel.NonnegativeConeT(2 * K)],
                                    settings)
    solution = solver.solve()
    status = str(solution.status)
    x = np.array(solution.x)
    if not np.all(np.isfinite(x)) or "Infeasible" in status:
        raise IllConditionedError(
            f"duration is too close to the minimum time for a grid of {K} intervals "
            f"(Clarabel: {status}); use more intervals or duration = T_min", "duration")
    u = np.diff(x[n - 1::n]) / h
    # The interior-point iterate fixes the active set (pieces at +-U); the exact optimum of
    # the discrete QP for that set is one sparse KKT solve, checked and corrected by
    # primal-dual active-set steps.
    active = np.abs(u) >= bound * (1.0 - 1e-6)
    sign = np.where(u >= 0.0, 1.0, -1.0)
    full_P = (P + P.T - sparse.diags(P.diagonal())).tocsc()
    for _ in range(8):
        idx = np.flatnonzero(active)
        constraints = sparse.vstack([A_eq, sparse.diags(sign[idx]) @ D[idx]]).tocsc()
        kkt = sparse.bmat([[full_P, constraints.T], [constraints, None]], format="csc")
        rhs = np.concatenate([np.zeros(nv), b_eq, bound * h[idx]])
        solution_kkt = spsolve(kkt, rhs)
        if not np.all(np.isfinite(solution_kkt)):
            break
        u_new = np.diff(solution_kkt[n - 1:nv:n]) / h
        # Stationarity P x + C' lambda = 0 with the bound rows written as sign * (...) <= U h:
        # a valid active bound has lambda >= 0.
        multipliers = solution_kkt[nv + n_eq:]
        over = (~active) & (np.abs(u_new) > bound * (1.0 + 1e-12))
        scale = 1.0 + np.max(np.abs(multipliers), initial=0.0)
        wrong = multipliers < -1e-9 * scale
        if not over.any() and not wrong.any():
            u_new[active] = sign[active] * bound  # exactly at the bound
            return _meet_end_state(n, u_new, ~active, breakpoints)
        sign = np.where(over, np.where(u_new >= 0.0, 1.0, -1.0), sign)
        active = active | over
        active[idx[wrong]] = False
    # No consistent active set (e.g. chattering near the junctions of higher-order singular
    # arcs, Fuller's phenomenon): keep the interior-point solution, accurate to its
    # tolerance, with the end state made exact.
    if "Solved" not in status:
        raise IllConditionedError(
            f"duration is too close to the minimum time for a grid of {K} intervals (Clarabel: "
            f"{status}); use more intervals or duration = T_min", "duration")
    active = np.abs(u) >= bound * (1.0 - 1e-6)
    u = np.where(active, np.where(u >= 0.0, bound, -bound), u)
    return _meet_end_state(n, u, ~active, breakpoints)


def _meet_end_state(n: int, u: np.ndarray, free: np.ndarray, breakpoints: np.ndarray):
    """The minimum-norm change of the free pieces that makes the end state (1, 0, ..., 0)
    exact to rounding (the KKT solve leaves ~1e-14)."""
    a, b = 1.0 - breakpoints[:-1], 1.0 - breakpoints[1:]
    h = np.diff(breakpoints)
    # x^(j)(1) = sum_k u_k (a_k^p - b_k^p) / p!, p = n - j, with a_k^p - b_k^p written as
    # h_k sum_i a_k^i b_k^(p-1-i) (no cancellation).
    moments = np.empty((n, h.size))
    for j in range(n):
        p = n - j
        moments[j] = h * sum(a ** i * b ** (p - 1 - i) for i in range(p)) / math.factorial(p)
    target = np.zeros(n)
    target[0] = 1.0
    u = u.copy()
    if free.sum() >= n:
        correction, *_ = np.linalg.lstsq(moments[:, free], target - moments @ u, rcond=None)
        u[free] += correction
    _check_end_state(moments, u, target)
    return u


def _check_end_state(moments: np.ndarray, u: np.ndarray, target: np.ndarray) -> None:
    """Fail loudly rather than return a trajectory that misses its end state."""
    residual = np.abs(moments @ u - target)
    scale = np.maximum(1.0, np.abs(moments) @ np.abs(u))
    if np.any(residual > 1e-10 * scale):
        raise IllConditionedError(
            f"duration could not be met to the accuracy contract (end-state residual "
            f"{float(np.max(residual / scale)):.1e} of its scale); this order/cost_order/"
            f"duration is beyond what the QP resolves", "duration")


def bounded_effort(start, end, duration, *, order=3, cost_order=None, max_control,
                   start_time=0.0, intervals=1000):
    """Minimise ``1/2 int (d^m x/dt^m)^2 dt`` subject to ``|d^n x/dt^n| <= max_control``.

    Parameters
    ----------
    start, end : float or array_like of shape (dims,)
        Positions at the two ends (m); each axis is planned on its own (the cost and the
        bounds separate), so a vector movement need not be a straight line.
    duration : float
        Movement time T, s; at least the minimum time T_min (eq. 42) of every axis.
    order : int, optional
        Order n >= 2 of the integrator whose n-th derivative is bounded (default 3, jerk),
        up to :data:`MAX_ORDER`.
    cost_order : int, optional
        Order m of the minimised derivative, 1 <= m < n; default n - 1 (comment 3: minimum
        acceleration for n = 3).
    max_control : float or array_like of shape (dims,)
        Bound U on ``|x^(n)|``, m/s**n, a scalar (every axis) or one per axis.
    start_time : float, optional
        Time of the start, s.
    intervals : int, optional
        Number of zero-order-hold control pieces, 4 n to 100000 (default 1000).

    Returns
    -------
    Trajectory
        A piecewise polynomial (one piece per control interval, per axis). ``cost()`` is
        ``1/2 sum_d int (x_d^(m))^2 dt``, computed exactly from the pieces. At
        ``T = T_min`` (to 1e-12 relative) it is the minimum-time trajectory.

    Raises
    ------
    InfeasibleError
        ``duration < T_min`` (the message gives T_min).
    IllConditionedError
        ``order`` above :data:`MAX_ORDER`, or a solve that cannot meet the end state to
        1e-10 of its scale (e.g. ``duration`` so close above T_min that Clarabel stalls).
    """
    start_values, end_values, scalar = _validation.start_and_end(start, end)
    duration = _validation.positive("duration", duration)
    start_time = _validation.finite("start_time", start_time)
    n = _order(order)
    if n < 2:
        raise InvalidArgumentError(
            f"order must be an integer >= 2 for bounded_effort (cost_order < order), got {order!r}",
            "order")
    if n > MAX_ORDER:
        raise IllConditionedError(
            f"order must be at most {MAX_ORDER} for bounded_effort, got {n}", "order")
    m = n - 1 if cost_order is None else _validation.integer("cost_order", cost_order, minimum=1)
    if not m < n:
        raise InvalidArgumentError(
            f"cost_order must be an integer from 1 to order - 1 = {n - 1}, got {cost_order!r}",
            "cost_order")
    if max_control is None:
        raise InvalidArgumentError("max_control must be a positive bound, got None", "max_control")
    intervals = _validation.integer("intervals", intervals, minimum=4 * n)
    if intervals > _MAX_INTERVALS:
        raise InvalidArgumentError(
            f"intervals must be an integer from {4 * n} to {_MAX_INTERVALS}, got {intervals}",
            "intervals")
    dims = len(start_values)
    bounds = _bounds(max_control, dims)
    bounds = bounds * dims if len(bounds) == 1 else bounds
    lengths = [b - a for a, b in zip(start_values, end_values)]
    minimum_times = [_core.minimum_time_duration(n, abs(L), U) for L, U in zip(lengths, bounds)]
    t_min = max(minimum_times)
    if duration < t_min * (1.0 - _RELATIVE_GAP):
        raise InfeasibleError(
            f"duration must be at least the minimum time T_min = {t_min!r} s for "
            f"max_control={max_control!r} and order={n} (eq. 42), got {duration!r}", "duration")
    ubar = _core.minimum_time_normalized_control(n)
    breakpoints, controls = [], []
    for L, t_axis in zip(lengths, minimum_times):
        if L == 0.0:
            breakpoints.append([0.0, 1.0])
            controls.append([0.0])
            continue
        theta = t_axis / duration
        if theta >= 1.0 - _RELATIVE_GAP:
            breakpoints.append([])
            controls.append([])  # the exact minimum-time profile
            continue
        bound = ubar / theta ** n
        special = (1.0 - theta) / 2.0 + theta * np.asarray(
            _core.minimum_time_switch_fractions(n))
        grid = _grid(intervals, special)
        u = np.clip(_solve_axis(n, m, bound, grid), -bound, bound)
        breakpoints.append(grid.tolist())
        controls.append(u.tolist())
    core = _core.piecewise_control_trajectory(start_values, end_values, start_time, duration, n,
                                              breakpoints, controls, m, scalar)
    parameters = {"start": start, "end": end, "duration": duration, "order": order,
                  "cost_order": cost_order, "max_control": max_control,
                  "start_time": start_time, "intervals": intervals}
    criterion = (f"1/2 int_0^T (d^{m} x / dt^{m})^2 dt subject to |d^{n} x / dt^{n}| <= "
                 f"max_control")
    return Trajectory(core, "bounded_effort", parameters, criterion)
