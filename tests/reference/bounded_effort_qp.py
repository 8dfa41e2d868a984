"""Recipe of tests/reference/bounded_effort_qp.json: upper bounds on the bounded-effort optimum.

For order n, cost order m = n - 1 and T = ratio T_min, in normalised units (T = 1, L = 1,
|u| <= Ubar = 4^(n-1) (n-1)! ratio^n), the zero-order-hold control on N uniform intervals
is a feasible control of the continuous problem, so the optimum of this QP is an upper bound
on the exact optimum J = 1/2 int_0^1 (x^(m))^2 ds; its gap closes like 1/N^2. Modelled in
cvxpy (an independent modelling library, not a test dependency), solved by Clarabel, with the
exact state transition of the chain over each interval and the exact cost of each interval
(Gauss-Legendre on the polynomial x^(m) of each piece). Run:
    python tests/reference/bounded_effort_qp.py
"""

import json
import math
from pathlib import Path

import cvxpy as cp
import numpy as np

CASES = [(2, 1.5), (3, 1.2), (3, 3.0), (4, 1.05), (4, 1.5), (5, 1.05), (5, 2.0), (6, 5.0), (7, 2.0),
         (8, 1.2), (9, 1.5), (10, 1.2), (11, 1.2), (12, 2.0),
         (6, 1.001), (7, 1.01), (8, 1.001), (9, 1.01), (10, 1.001), (11, 1.01), (12, 1.01)]
INTERVALS = 2000


def state_scales(n):
    """max |x^(i)| over [0, 1] of the unit minimum-time movement (switchings sin^2(pi k / 2n)),
    by exact integration of the chain on a fine grid: only used to scale the QP's unknowns."""
    bound = 4 ** (n - 1) * math.factorial(n - 1)
    switches = np.sin(np.pi * np.arange(n + 1) / (2 * n)) ** 2
    s = np.linspace(0.0, 1.0, 20001)
    # x^(i)(s) = bound / (n-i)! sum_k (-1)^k 2^[k>0] (s - tau_k)_+^(n-i) (truncated powers).
    scales = []
    for i in range(n):
        total = np.zeros_like(s)
        for k, tau in enumerate(switches[:-1]):
            weight = 1.0 if k == 0 else 2.0
            total += (-1) ** k * weight * np.clip(s - tau, 0.0, None) ** (n - i)
        scales.append(np.max(np.abs(total)) * bound / math.factorial(n - i))
    return np.array(scales)


def upper_bound(n, ratio, intervals=INTERVALS):
    m = n - 1
    bound = 4 ** (n - 1) * math.factorial(n - 1) * ratio ** n
    h = 1.0 / intervals
    scale = state_scales(n)
    # Unknowns z_i = x^(i) / scale_i at the breakpoints and w = u / bound on each piece.
    a = np.array([[h ** (j - i) / math.factorial(j - i) * scale[j] / scale[i] if j >= i else 0.0
                   for j in range(n)] for i in range(n)])
    b = np.array([bound * h ** (n - i) / math.factorial(n - i) / scale[i] for i in range(n)])
    w = cp.Variable(intervals)
    z = cp.Variable((intervals + 1, n))
    target = np.zeros(n)
    target[0] = 1.0 / scale[0]
    constraints = [z[0] == 0, z[intervals] == target, cp.abs(w) <= 1]
    constraints += [z[1:].T == a @ z[:-1].T + b.reshape(-1, 1) @ cp.reshape(w, (1, intervals), order="C")]
    # On a piece, x^(m)(t0 + s) = x_m + u s (m = n - 1): int_0^h (x_m + u s)^2 ds exactly, in
    # units of scale_m^2 (c = bound / scale_m).
    zm = z[:-1, m]
    c = bound / scale[m]
    # int_0^h (a + b s)^2 ds = h (a + b h / 2)^2 + b^2 h^3 / 12.
    cost = h * cp.sum_squares(zm + c * h / 2 * w) + c ** 2 * h ** 3 / 12 * cp.sum_squares(w)
    problem = cp.Problem(cp.Minimize(cost), constraints)
    problem.solve(solver=cp.CLARABEL)
    return 0.5 * problem.value * scale[m] ** 2, problem.status


def main():
    rows = []
    for n, ratio in CASES:
        value, status = upper_bound(n, ratio)
        rows.append({"order": n, "ratio": ratio, "intervals": INTERVALS, "cost_upper_bound": value,
                     "status": status})
        print(n, ratio, value, status, flush=True)
    out = Path(__file__).with_suffix(".json")
    out.write_text(json.dumps({"recipe": "tests/reference/bounded_effort_qp.py", "cases": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
