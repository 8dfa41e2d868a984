"""Optimality of natural/weighted plans, independently of any formula of the paper.

References: ``boundary_reference.exact_minimiser`` (exact rational least squares over
polynomials of degree 2n + 1, see its docstring for the recipe) and a perturbation test of the
criterion by Gauss-Legendre quadrature. Random problems are seeded hypothesis draws.

Accuracy contract (docs/boundary-conditions.md), in normalised units (T = 1, positions scale
``X = max(1, max |x|)``, N = 2n - 1): for every derivative nu,
``|error of x^(nu)| <= eps_nu = (1e-11 + 1e-14 * condition) * N!/(N - nu)! * X`` and the
criterion's error is ``<= 2 sqrt(J) eps_n + eps_n^2``, for orders 1..12; otherwise
IllConditionedError.
"""

import math
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import reachplan as rp

sys.path.insert(0, str(Path(__file__).parent))
from boundary_reference import evaluate, exact_minimiser, exact_rank  # noqa: E402

SAMPLES = [Fraction(k, 16) for k in range(17)]


@st.composite
def problems(draw, orders):
    n = draw(st.sampled_from(orders))
    entries, arguments = {}, {}
    for end in (0, 1):
        for i in range(n):
            kind = draw(st.sampled_from(["fixed", "natural", "weighted"]))
            value = Fraction(draw(st.integers(-100, 100)), 50)
            if kind == "fixed":
                entries[(end, i)] = ("fixed", value)
                arguments[(end, i)] = float(value)
            elif kind == "weighted":
                weight = Fraction(2) ** draw(st.integers(-8, 8))
                entries[(end, i)] = ("weighted", value, weight)
                arguments[(end, i)] = rp.weighted(float(value), normalized_weight=float(weight))
            else:
                arguments[(end, i)] = rp.natural
    return n, entries, arguments


def plan(n, arguments, duration=1.0):
    return rp.minimum_effort(arguments[(0, 0)], arguments[(1, 0)], duration, order=n,
                             initial=[arguments[(0, i)] for i in range(1, n)],
                             final=[arguments[(1, i)] for i in range(1, n)])


def check_against_reference(n, entries, arguments):
    unique = exact_rank(n, list(entries)) == n
    if not unique:
        with pytest.raises(rp.IllPosedProblemError) as info:
            plan(n, arguments)
        assert "Fix or weight" in str(info.value)
        return None
    try:
        reach = plan(n, arguments)
    except rp.IllConditionedError as error:
        assert "float64" in str(error)
        return None
    coefficients, cost = exact_minimiser(n, entries)
    # The optimum is a polynomial of degree 2n - 1 (the reference has 2 spare degrees).
    assert all(c == 0 for c in coefficients[2 * n:])
    condition = getattr(reach, "condition", 1.0)
    tolerance = 1e-11 + 1e-14 * condition
    s = np.array([float(x) for x in SAMPLES])
    scale = max(1.0, max(abs(float(evaluate(coefficients, x))) for x in SAMPLES))
    for nu in range(n + 1):
        expected = np.array([float(evaluate(coefficients, x, nu)) for x in SAMPLES])
        resolution = math.prod(range(2 * n - nu, 2 * n)) * scale
        error = np.max(np.abs(reach(s, nu) - expected))
        assert error <= tolerance * resolution, (nu, error, resolution, condition)
    eps_n = tolerance * resolution
    assert abs(reach.cost() - float(cost)) <= 2 * math.sqrt(float(cost)) * eps_n + eps_n**2 \
        + 1e-13 * float(cost)
    return reach


@settings(derandomize=True, deadline=None, max_examples=120,
          suppress_health_check=[HealthCheck.too_slow])
@given(problems(orders=range(1, 9)))
def test_random_problems_match_exact_minimisation(problem):
    check_against_reference(*problem)


@settings(derandomize=True, deadline=None, max_examples=25,
          suppress_health_check=[HealthCheck.too_slow])
@given(problems(orders=range(9, 13)))
def test_high_orders_meet_the_contract_or_raise(problem):
    check_against_reference(*problem)


def criterion(reach, n, entries, duration=1.0):
    nodes, weights = np.polynomial.legendre.leggauss(n + 4)
    t = duration * (nodes + 1) / 2
    total = 0.5 * duration / 2 * np.sum(weights * reach(t, n) ** 2)
    for (end, i), spec in entries.items():
        if spec[0] == "weighted":
            total += 0.5 * float(spec[2]) * (reach(float(end) * duration, i) - float(spec[1])) ** 2
    return total


@settings(derandomize=True, deadline=None, max_examples=60)
@given(problems(orders=range(1, 7)), st.integers(0, 2**32 - 1))
def test_criterion_increases_under_perturbations_keeping_hard_conditions(problem, seed):
    """J(x + e d) > J(x) for perturbations d that vanish with every fixed derivative:
    d(s) = s^m0 (1 - s)^m1 q(s) with m0, m1 above the highest fixed order at each end."""
    n, entries, arguments = problem
    if exact_rank(n, list(entries)) < n:
        return
    reach = plan(n, arguments)
    if not isinstance(reach, rp.BoundaryTrajectory):
        return
    rng = np.random.default_rng(seed)
    m = [1 + max([i for (e, i), spec in entries.items() if e == end and spec[0] == "fixed"],
                 default=-1) for end in (0, 1)]
    base = criterion(reach, n, entries)
    poly = np.polynomial.Polynomial
    for _ in range(3):
        d = poly([0, 1]) ** m[0] * poly([1, -1]) ** m[1] * poly(rng.normal(size=3))
        values = {eps: criterion(Perturbed(reach, d, eps), n, entries)
                  for eps in (1e-3, -1e-3, 0.1, 1e-4, -1e-4)}
        for eps in (1e-3, -1e-3, 0.1):
            assert values[eps] >= base - 1e-12 * max(1.0, base), (eps, values[eps], base)
        # Stationarity: the directional derivative vanishes (J is quadratic in eps).
        slope = values[1e-4] - values[-1e-4]
        curvature = values[1e-4] + values[-1e-4] - 2 * base
        assert abs(slope) <= 1e-3 * abs(curvature) + 1e-11 * max(1.0, base), (slope, curvature)


class Perturbed:
    """reach + eps * d, evaluated like a trajectory (normalised time)."""

    def __init__(self, reach, d, eps):
        self.reach, self.d, self.eps = reach, d, eps

    def __call__(self, t, nu=0):
        return self.reach(t, nu) + self.eps * self.d.deriv(nu)(np.asarray(t)) if nu else \
            self.reach(t) + self.eps * self.d(np.asarray(t))


def test_matrix_weight_matches_exact_minimisation():
    """An off-diagonal PSD matrix over velocity and acceleration at the end (order 4)."""
    n = 4
    weight = [[Fraction(4), Fraction(-2)], [Fraction(-2), Fraction(3)]]
    targets = [Fraction(1, 2), Fraction(-1)]
    entries = {(0, i): ("fixed", Fraction(0)) for i in range(4)}
    entries[(1, 0)] = ("fixed", Fraction(1))
    coefficients, cost = exact_minimiser(n, entries, matrices=[(1, [1, 2], weight, targets)])
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=n, initial=[0.0, 0.0, 0.0],
                              final=rp.weighted_state([0.5, -1.0], [[4.0, -2.0], [-2.0, 3.0]]))
    s = np.array([float(x) for x in SAMPLES])
    for nu in range(n + 1):
        expected = np.array([float(evaluate(coefficients, x, nu)) for x in SAMPLES])
        assert np.max(np.abs(reach(s, nu) - expected)) <= 1e-11 * max(1, np.abs(expected).max())
    assert reach.cost() == pytest.approx(float(cost), rel=1e-12)


def test_uniqueness_rule_matches_exact_rank_for_contiguous_orders():
    for n in range(1, 9):
        for k0 in range(n + 1):
            for kt in range(n + 1):
                fixed_start = [0.0] * (k0 - 1) + [rp.natural] * (n - k0) if k0 else [rp.natural] * (n - 1)
                fixed_end = [0.0] * (kt - 1) + [rp.natural] * (n - kt) if kt else [rp.natural] * (n - 1)
                start = 0.0 if k0 else rp.natural
                end = 1.0 if kt else rp.natural
                constrained = [(0, i) for i in range(k0)] + [(1, i) for i in range(kt)]
                unique = exact_rank(n, constrained) == n
                assert unique == (k0 + kt >= n)
                if n == 1:
                    fixed_start, fixed_end = [], []
                if unique:
                    plan_ = rp.minimum_effort(start, end, 1.0, order=n, initial=fixed_start or None,
                                              final=fixed_end or None) if (k0 < n or kt < n) else None
                    assert plan_ is None or np.isfinite(plan_.cost())
                else:
                    with pytest.raises(rp.IllPosedProblemError):
                        rp.minimum_effort(start, end, 1.0, order=n, initial=fixed_start or None,
                                          final=fixed_end or None)
