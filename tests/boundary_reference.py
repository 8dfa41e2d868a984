"""Independent exact reference for the boundary-condition tests (not reachplan code).

Recipe: minimise criterion (26) in normalised time exactly, over polynomials
p(s) = sum_k c_k s^k of degree 2n + 1 (two degrees MORE than the 2n - 1 the theory predicts, so
the test does not assume where the optimum lies), with rational arithmetic (sympy's
DomainMatrix over QQ): the KKT system of the equality-constrained convex quadratic

    1/2 c^T H c + 1/2 sum_w w (r_w . c - t_w)^2 + 1/2 (R c - t)^T W (R c - t),  A c = b,

with H_jk = int_0^1 (s^j)^(n) (s^k)^(n) ds = j_(n) k_(n) / (j + k - 2n + 1) (falling
factorials) and r the derivative rows of the monomials at s = 0 or 1. No formula of the paper
is used.
"""

from fractions import Fraction

from sympy import QQ, Rational
from sympy.polys.matrices import DomainMatrix


def falling(k, i):
    v = 1
    for m in range(i):
        v *= k - m
    return v


def derivative_row(end, i, size):
    """Row of the i-th derivative of s^k, k < size, at s = end (0 or 1)."""
    if end == 0:
        return [Fraction(falling(k, i)) if k == i else Fraction(0) for k in range(size)]
    return [Fraction(falling(k, i)) for k in range(size)]


def exact_minimiser(n, entries, matrices=(), extra_degree=2):
    """entries: dict (end, i) -> ("fixed", value) | ("weighted", target, weight) (others
    natural); values are Fractions. matrices: list of (end, orders, W (k x k Fractions),
    targets). Returns (coefficients as Fractions (monomial, degree 2n - 1 + extra_degree),
    cost as Fraction)."""
    size = 2 * n + extra_degree
    q = [[Fraction(0)] * size for _ in range(size)]
    g = [Fraction(0)] * size
    for j in range(n, size):
        for k in range(n, size):
            q[j][k] = Fraction(falling(j, n) * falling(k, n), j + k - 2 * n + 1)
    constraints = []
    constant = Fraction(0)
    for (end, i), spec in entries.items():
        row = derivative_row(end, i, size)
        if spec[0] == "fixed":
            constraints.append((row, spec[1]))
        elif spec[0] == "weighted":
            t, w = spec[1], spec[2]
            for a in range(size):
                g[a] += w * t * row[a]
                for b in range(size):
                    q[a][b] += w * row[a] * row[b]
            constant += w * t * t / 2
    for end, orders, weight, targets in matrices:
        rows = [derivative_row(end, o, size) for o in orders]
        k = len(orders)
        for r in range(k):
            for c in range(k):
                w = weight[r][c]
                for a in range(size):
                    g[a] += w * targets[c] * rows[r][a]
                    for b in range(size):
                        q[a][b] += w * rows[r][a] * rows[c][b]
                constant += w * targets[r] * targets[c] / 2
    m = len(constraints)
    dim = size + m
    kkt = [[Fraction(0)] * dim for _ in range(dim)]
    rhs = [Fraction(0)] * dim
    for a in range(size):
        for b in range(size):
            kkt[a][b] = q[a][b]
        rhs[a] = g[a]
    for r, (row, value) in enumerate(constraints):
        for a in range(size):
            kkt[size + r][a] = row[a]
            kkt[a][size + r] = row[a]
        rhs[size + r] = value
    to_qq = lambda x: QQ(x.numerator, x.denominator)
    matrix = DomainMatrix([[to_qq(x) for x in row] for row in kkt], (dim, dim), QQ)
    vector = DomainMatrix([[to_qq(x)] for x in rhs], (dim, 1), QQ)
    solution = matrix.lu_solve(vector).to_Matrix()
    c = [Fraction(int(Rational(solution[a]).p), int(Rational(solution[a]).q)) for a in range(size)]
    cost = sum(c[a] * q[a][b] * c[b] for a in range(size) for b in range(size)) / 2 \
        - sum(g[a] * c[a] for a in range(size)) + constant
    return c, cost


def evaluate(c, s, nu=0):
    """nu-th derivative of sum c_k s^k at a Fraction s, exactly."""
    return sum(ck * falling(k, nu) * s ** (k - nu) for k, ck in enumerate(c) if k >= nu)


def exact_rank(n, constrained, matrices=()):
    """Rank of the derivative rows of the monomials of degree < n over the constrained
    (end, i) entries and matrix-weight rows (exact, for the uniqueness test)."""
    rows = [derivative_row(end, i, n) for end, i in constrained]
    for end, orders, weight in matrices:
        drows = [derivative_row(end, o, n) for o in orders]
        for r in range(len(orders)):
            rows.append([sum(weight[r][c] * drows[c][k] for c in range(len(orders)))
                         for k in range(n)])
    if not rows:
        return 0
    to_qq = lambda x: QQ(x.numerator, x.denominator)
    return DomainMatrix([[to_qq(x) for x in r] for r in rows], (len(rows), n), QQ).rank()
