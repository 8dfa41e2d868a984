"""Benchmark: weighted boundary conditions, reachplan vs CasADi + IPOPT and NumPy.

Run:  python benchmarks/bench_boundary.py [--plans 100000] [--rounds 7]

1. One plan of the weighted-acceleration family (eq. 30, order 3) from Python:
   reachplan.minimum_effort vs CasADi + IPOPT (multiple shooting, N = 100 intervals, exact
   discretisation of the triple integrator with piecewise-constant jerk; the NLP is built once
   and re-solved with new parameters L, T, w). reachplan plans 200 movements with new L, T
   per call, reusing one rp.weighted(0.0, normalized_weight=12) entry (also timed: a new
   entry in every call). Errors are max |x - x_eq30| / L on the nodes.
2. Many plans: reachplan.plan_batch vs a NumPy-vectorised solve of the same 6 x 6 linear
   systems (monomial coefficients: the four fixed conditions and the two corrected natural
   conditions -x'''(0) + wbar x''(0) = 0, x'''(1) + wbar x''(1) = 0), built in NumPy,
   np.linalg.solve on the stacked matrices, and the same outputs as plan_batch (Bernstein
   coefficients and the criterion).
Ratios are printed; timings are the best of interleaved rounds of both tools, so that both
see the same machine load (the batch part also prints the median of the ratios measured back
to back in each round).
"""

from __future__ import annotations

import argparse
import os

# NumPy's solve of 6 x 6 systems runs on one thread either way; OpenBLAS's idle worker threads
# otherwise keep spinning after each NumPy round and take the second core from the plan_batch
# round that follows (measured: NumPy's own time does not change).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from timing import best_time  # noqa: E402

import reachplan as rp  # noqa: E402


def exact_eq30(s, wbar):
    return s**2 * (30 + 10 * wbar * s - 15 * (2 + wbar) * s**2 + 6 * (2 + wbar) * s**3) / (12 + wbar)


def casadi_solver(intervals=100):
    import casadi as ca

    p = ca.MX.sym("p", 3)  # distance L, duration T, physical weight w
    L, T, w = p[0], p[1], p[2]
    h = T / intervals
    X = ca.MX.sym("X", 3, intervals + 1)
    U = ca.MX.sym("U", intervals)
    g = [X[0, 0], X[1, 0], X[0, intervals] - L, X[1, intervals]]
    cost = 0
    for k in range(intervals):
        x, v, a, j = X[0, k], X[1, k], X[2, k], U[k]
        nxt = ca.vertcat(x + v * h + a * h**2 / 2 + j * h**3 / 6, v + a * h + j * h**2 / 2, a + j * h)
        g.append(X[:, k + 1] - nxt)
        cost += 0.5 * j**2 * h
    cost += 0.5 * w * (X[2, 0] ** 2 + X[2, intervals] ** 2)
    nlp = {"x": ca.vertcat(ca.vec(X), U), "p": p, "f": cost, "g": ca.vertcat(*g)}
    options = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
               "ipopt.tol": 1e-12}
    solver = ca.nlpsol("eq30", "ipopt", nlp, options)
    size = 3 * (intervals + 1) + intervals

    def solve(distance, duration, weight):
        result = solver(x0=np.zeros(size), p=[distance, duration, weight], lbg=0, ubg=0)
        z = np.array(result["x"]).ravel()
        return z[: 3 * (intervals + 1)].reshape(intervals + 1, 3)  # column-major vec -> rows

    return solve, intervals


def numpy_batch(distance, duration, weight):
    """Stacked 6 x 6 systems in NumPy, then Bernstein coefficients and cost like plan_batch."""
    wbar = weight * duration
    count = distance.size
    A = np.zeros((count, 6, 6))
    b = np.zeros((count, 6))
    k = np.arange(6.0)
    A[:, 0, 0] = 1.0
    A[:, 1, 1] = 1.0
    A[:, 2, :] = 1.0
    A[:, 3, 1:] = k[1:]
    third_at_0 = np.array([0, 0, 0, 6.0, 0, 0])
    second_at_0 = np.array([0, 0, 2.0, 0, 0, 0])
    third_at_1 = np.array([0, 0, 0, 6.0, 24.0, 60.0])
    second_at_1 = np.array([0, 0, 2.0, 6.0, 12.0, 20.0])
    A[:, 4, :] = -third_at_0 + wbar[:, None] * second_at_0
    A[:, 5, :] = third_at_1 + wbar[:, None] * second_at_1
    b[:, 2] = distance
    c = np.linalg.solve(A, b[..., None])[..., 0]
    # Monomial -> Bernstein (degree 5): b_j = sum_{i<=j} C(j,i)/C(5,i) c_i.
    from math import comb
    M = np.array([[comb(j, i) / comb(5, i) if i <= j else 0.0 for i in range(6)] for j in range(6)])
    bernstein = c @ M.T
    # Criterion: 1/2 int x'''^2 + wbar/2 (x''(0)^2 + x''(1)^2), normalised, then physical.
    d3 = np.stack([6 * c[:, 3], 24 * c[:, 4], 60 * c[:, 5]], axis=1)  # x''' = d0 + d1 s + d2 s^2
    H = np.array([[1, 1 / 2, 1 / 3], [1 / 2, 1 / 3, 1 / 4], [1 / 3, 1 / 4, 1 / 5]])
    effort = 0.5 * np.einsum("ni,ij,nj->n", d3, H, d3)
    acc0 = 2 * c[:, 2]
    acc1 = c @ second_at_1
    cost = (effort + 0.5 * wbar * (acc0**2 + acc1**2)) * duration**-5
    return bernstein, cost


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plans", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=7, help="interleaved rounds of the batch part")
    args = parser.parse_args()
    rng = np.random.default_rng(1)

    # ---------------------------------------------------------------- 1. one plan
    distance, duration, wbar = 0.3, 0.5, 12.0
    weight = wbar / duration

    # The weighted entry is built once and reused; every call has new data (L, T), like the
    # CasADi re-solves below (with wbar fixed, the physical weight w = wbar / T changes too).
    entry = rp.weighted(0.0, normalized_weight=wbar)
    moves = [(0.2 + 0.3 * rng.random(), 0.3 + 0.5 * rng.random()) for _ in range(200)]
    plan = rp.minimum_effort

    def ours_new_data():
        for L, T in moves:
            plan(0.0, L, T, order=3, initial=[0.0, entry], final=[0.0, entry])

    def ours_new_entries():
        for L, T in moves:
            w = rp.weighted(0.0, wbar / T)
            plan(0.0, L, T, order=3, initial=[0.0, w], final=[0.0, w])

    def ours():
        return rp.minimum_effort(0.0, distance, duration, order=3, initial=[0.0, entry],
                                 final=[0.0, entry])

    solve, intervals = casadi_solver()
    solve(0.25, 0.6, 30.0)  # warm up
    cases = [(0.2 + 0.3 * rng.random(), 0.3 + 0.5 * rng.random(), 100 * rng.random()) for _ in range(10)]

    def casadi_new_data():
        for case in cases:
            solve(*case)

    # Interleaved rounds (the machine's load changes over seconds): best round of each.
    t_ours = t_ours_entries = t_casadi = np.inf
    for _ in range(5):
        t_ours = min(t_ours, best_time(ours_new_data, repeat=3, number=2) / len(moves))
        t_ours_entries = min(t_ours_entries, best_time(ours_new_entries, repeat=3, number=2) / len(moves))
        t_casadi = min(t_casadi, best_time(casadi_new_data, repeat=1) / len(cases))
    nodes = np.linspace(0.0, 1.0, intervals + 1)
    states = solve(distance, duration, weight)
    exact = exact_eq30(nodes, wbar)
    error_casadi = np.max(np.abs(states[:, 0] / distance - exact))
    reach = ours()
    error_ours = np.max(np.abs(reach(nodes * duration) / distance - exact))
    print("1. One weighted-boundary plan (order 3, eq. 30, wbar = 12) from Python")
    print(f"   reachplan.minimum_effort : {t_ours * 1e6:10.2f} us   max error / L = {error_ours:.1e}")
    print(f"     (a new rp.weighted(...) built in every call: {t_ours_entries * 1e6:.2f} us)")
    print(f"   CasADi + IPOPT (N = 100) : {t_casadi * 1e6:10.2f} us   max error / L = {error_casadi:.1e}")
    print(f"   ratio (CasADi / reachplan): {t_casadi / t_ours:,.0f}x faster")

    # ---------------------------------------------------------------- 2. batch
    count = args.plans
    distance = rng.uniform(0.1, 0.5, count)
    duration = rng.uniform(0.25, 0.8, count)
    weight = rng.uniform(0.0, 200.0, count)
    entry = rp.weighted(0.0, weight)

    def batch():
        return rp.plan_batch(0.0, distance, duration, order=3, initial=[0.0, entry],
                             final=[0.0, entry])

    # Interleaved rounds, as above: the best round of each, and the median of the ratios
    # measured back to back in each round.
    t_batch = t_numpy = np.inf
    paired = []
    batch()
    numpy_batch(distance, duration, weight)
    for _ in range(args.rounds):
        ours_round = best_time(batch, repeat=3)
        numpy_round = best_time(lambda: numpy_batch(distance, duration, weight), repeat=3)
        t_batch, t_numpy = min(t_batch, ours_round), min(t_numpy, numpy_round)
        paired.append(numpy_round / ours_round)
    result = batch()
    bernstein, cost = numpy_batch(distance, duration, weight)
    s = np.linspace(0.0, 1.0, 21)
    exact = distance[:, None] * exact_eq30(s[None, :], (weight * duration)[:, None])
    # batch(t) takes absolute times shared by every plan: evaluate each plan at its own
    # s * T through its trajectory is slow, so compare at common times t and s = t / T.
    t = np.linspace(0.0, duration.min(), 21)
    s_each = t[None, :] / duration[:, None]
    exact_at_t = distance[:, None] * exact_eq30(s_each, (weight * duration)[:, None])
    error_batch = np.max(np.abs(result(t) - exact_at_t) / distance[:, None])
    from math import comb
    basis = np.array([[comb(5, j) * x**j * (1 - x) ** (5 - j) for j in range(6)] for x in s])
    error_numpy = np.max(np.abs(bernstein @ basis.T - exact) / distance[:, None])
    exact_cost = distance**2 * duration**-5 * 360 * (weight * duration + 2) / (weight * duration + 12)
    print(f"2. Batch of {count} plans (order 3, eq. 30, random L, T, w)")
    print(f"   reachplan.plan_batch     : {t_batch / count * 1e9:8.1f} ns/plan   max error / L = "
          f"{error_batch:.1e}   cost rel. error = {np.max(np.abs(result.cost / exact_cost - 1)):.1e}")
    print(f"   NumPy stacked solve      : {t_numpy / count * 1e9:8.1f} ns/plan   max error / L = "
          f"{error_numpy:.1e}   cost rel. error = {np.max(np.abs(cost / exact_cost - 1)):.1e}")
    print(f"   ratio (NumPy / reachplan): {t_numpy / t_batch:.1f}x faster per plan (best rounds), "
          f"{np.median(paired):.1f}x (median of the {args.rounds} paired rounds)")
    print(f"   load average at the end: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
