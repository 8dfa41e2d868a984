"""Natural and weighted boundary conditions (paper Section III): closed forms.

Reference values come from sympy in this file (exact rational minimisation of the criterion
(26) with a symbolic weight), never from reachplan.
"""

import math

import numpy as np
import pytest
import sympy as sp

import reachplan as rp

S = sp.Symbol("s")
W = sp.Symbol("w", nonnegative=True)


def sympy_weighted_jerk():
    """Recipe: minimise 1/2 int_0^1 x'''^2 ds + w/2 (x''(0)^2 + x''(1)^2) over quintics with
    x(0) = x'(0) = 0, x(1) = 1, x'(1) = 0 (the optimum of (26) is a quintic; the gradient in
    the two free coefficients vanishes). Returns x(s) as a rational function of w."""
    c = sp.symbols("c0:6")
    x = sum(ci * S**i for i, ci in enumerate(c))
    constraints = [x.subs(S, 0), sp.diff(x, S).subs(S, 0), x.subs(S, 1) - 1,
                   sp.diff(x, S).subs(S, 1)]
    solved = sp.solve(constraints, c[:4], dict=True)[0]
    x = x.subs(solved)
    cost = sp.integrate(sp.diff(x, S, 3) ** 2, (S, 0, 1)) / 2 + W / 2 * (
        sp.diff(x, S, 2).subs(S, 0) ** 2 + sp.diff(x, S, 2).subs(S, 1) ** 2)
    free = sp.solve([sp.diff(cost, c[4]), sp.diff(cost, c[5])], [c[4], c[5]], dict=True)[0]
    return sp.simplify(x.subs(free)), sp.simplify(cost.subs(free))


X_OF_W, COST_OF_W = sympy_weighted_jerk()
WBARS = [0, 1, 6, 12, 60, 1000]
GRID = np.linspace(0.0, 1.0, 41)


def plan_eq30(wbar, distance=1.0, duration=1.0, **kwargs):
    entry = rp.weighted(0.0, normalized_weight=wbar)
    return rp.minimum_effort(0.0, distance, duration, order=3, initial=[0.0, entry],
                             final=[0.0, entry], **kwargs)


def test_sympy_reference_is_equation_30():
    printed = S**2 * (30 + 10 * W * S - 15 * (2 + W) * S**2 + 6 * (2 + W) * S**3) / (12 + W)
    assert sp.simplify(X_OF_W - printed) == 0


@pytest.mark.parametrize("wbar", WBARS + [sp.oo])
def test_equation_30_exact_rational_coefficients(wbar):
    x = sp.limit(X_OF_W, W, sp.oo) if wbar is sp.oo else X_OF_W.subs(W, wbar)
    poly = sp.Poly(sp.expand(x), S)
    assert all(isinstance(c, sp.Rational) for c in poly.all_coeffs())
    reach = plan_eq30(math.inf if wbar is sp.oo else float(wbar))
    for nu in range(4):
        exact = sp.lambdify(S, sp.diff(x, S, nu))
        expected = np.array([float(exact(sp.Rational(k, 40))) for k in range(41)])
        assert np.max(np.abs(reach(GRID, nu) - expected)) <= 1e-12 * max(1, np.abs(expected).max())


@pytest.mark.parametrize("wbar", WBARS)
def test_equation_30_closed_forms(wbar):
    reach = plan_eq30(float(wbar))
    assert reach(0.5, 1) == pytest.approx(15 * (wbar + 10) / (8 * (wbar + 12)), abs=1e-13)
    assert reach(0.0, 2) == pytest.approx(60 / (wbar + 12), abs=1e-12)
    assert reach(1.0, 2) == pytest.approx(-60 / (wbar + 12), abs=1e-12)
    total = 360 * (wbar + 2) / (wbar + 12)
    assert reach.cost() == pytest.approx(total, rel=1e-12)
    assert reach.cost() == pytest.approx(float(COST_OF_W.subs(W, wbar)), rel=1e-12)
    assert reach.boundary_weights == {"initial[1]": float(wbar), "final[1]": float(wbar)}


def test_equation_24_natural_accelerations():
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, rp.natural],
                              final=[0.0, rp.natural])
    expected = GRID**2 * (2.5 - 2.5 * GRID**2 + GRID**3)
    assert np.max(np.abs(reach(GRID) - expected)) <= 1e-14
    assert reach.peak_speed == pytest.approx(25 / 16, abs=1e-13)
    assert reach.peak_speed_time == pytest.approx(0.5, abs=1e-9)
    assert reach.cost() == pytest.approx(60.0, rel=1e-13)
    assert reach.boundary_weights == {}


def test_limits_are_continuous():
    zero, small = plan_eq30(0.0), plan_eq30(1e-12)
    fixed, large = plan_eq30(math.inf), plan_eq30(1e12)
    for nu in range(4):
        assert np.max(np.abs(zero(GRID, nu) - small(GRID, nu))) <= 1e-10
        assert np.max(np.abs(fixed(GRID, nu) - large(GRID, nu))) <= 1e-9
    minimum_jerk = rp.minimum_jerk(0.0, 1.0, 1.0)
    assert np.max(np.abs(fixed(GRID, 1) - minimum_jerk(GRID, 1))) <= 1e-14
    assert fixed.cost() == pytest.approx(360.0, rel=1e-12)


@pytest.mark.parametrize("distance, duration, wbar", [(0.3, 0.5, 12.0), (-2.0, 3.0, 1.0),
                                                      (0.05, 0.25, 60.0)])
def test_physical_units_scale_with_normalised_weight(distance, duration, wbar):
    """x(t) = L xbar(t/T) with wbar = w T; cost = L^2 T^-5 times the normalised cost."""
    physical = rp.minimum_effort(1.0, 1.0 + distance, duration, order=3, start_time=2.0,
                                 initial=[0.0, rp.weighted(0.0, wbar / duration)],
                                 final=[0.0, rp.weighted(0.0, wbar / duration)])
    normalized = plan_eq30(wbar, distance, duration, start_time=2.0)
    xbar = sp.lambdify(S, X_OF_W.subs(W, wbar))
    t = 2.0 + duration * GRID
    assert np.max(np.abs(physical(t) - (1.0 + distance * xbar(GRID)))) <= 1e-12 * (1 + abs(distance))
    assert np.max(np.abs(physical(t, 1) - normalized(t, 1))) <= 1e-12 * abs(distance) / duration
    cost = distance**2 * duration**-5 * 360 * (wbar + 2) / (wbar + 12)
    assert physical.cost() == pytest.approx(cost, rel=1e-12)
    assert physical.boundary_weights["initial[1]"] == pytest.approx(wbar, rel=1e-15)


def test_notes_counter_example_order_2():
    """docs/corrections.md, point 1: n = 2, velocities fixed at 0, weight w on both positions (targets 0
    and 1): x(0) = 12/(w+24), x(T) = (w+12)/(w+24). The printed signs fail at w = 24."""
    for w in [0.5, 6.0, 24.0, 100.0]:
        reach = rp.minimum_effort(rp.weighted(0.0, w), rp.weighted(1.0, w), 1.0, order=2)
        assert reach.start == pytest.approx(12 / (w + 24), abs=1e-14)
        assert reach.end == pytest.approx((w + 12) / (w + 24), abs=1e-14)
        assert np.all(np.diff(reach(GRID)) >= 0)  # never moves backwards


def test_degenerate_unique_case_returns_lower_order_solution():
    """n = 4 with position and velocity fixed (2(k+1) = n): the cubic 3 s^2 - 2 s^3, zero
    cost (docs/corrections.md, point 2)."""
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=4, initial=[0.0, rp.natural, rp.natural],
                              final=[0.0, rp.natural, rp.natural])
    assert np.max(np.abs(reach(GRID) - (3 * GRID**2 - 2 * GRID**3))) <= 1e-14
    assert abs(reach.cost()) <= 1e-20


def test_asymmetric_weights_skew_the_profile():
    early = rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, rp.natural], final=[0.0, 0.0])
    late = rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, 0.0], final=[0.0, rp.natural])
    assert early.peak_speed_time < 0.5 < late.peak_speed_time
    assert early.peak_speed_time == pytest.approx(1 - late.peak_speed_time, abs=1e-9)


def test_matrix_weight_diagonal_equals_scalar_weights():
    """A diagonal weight_state equals the scalar weighted entries (orders not listed, or with
    a zero weight, are natural)."""
    scalar = rp.minimum_effort(0.0, 1.0, 1.0, order=4, final=[0.0, 0.0, 0.0],
                               initial=[rp.natural, rp.weighted(0.5, 3.0), rp.weighted(-1.0, 7.0)])
    listed = rp.minimum_effort(
        0.0, 1.0, 1.0, order=4, final=[0.0, 0.0, 0.0],
        initial=rp.weighted_state([0.5, -1.0], [[3.0, 0.0], [0.0, 7.0]], orders=[2, 3]))
    zero_velocity_weight = rp.minimum_effort(
        0.0, 1.0, 1.0, order=4, final=[0.0, 0.0, 0.0],
        initial=rp.weighted_state([0.0, 0.5, -1.0], [[0, 0, 0], [0, 3.0, 0], [0, 0, 7.0]]))
    for other in (listed, zero_velocity_weight):
        for nu in range(4):
            assert np.max(np.abs(other(GRID, nu) - scalar(GRID, nu))) <= 1e-11
        assert other.cost() == pytest.approx(scalar.cost(), rel=1e-12)
    assert listed.boundary_weights["initial.weight_matrix"].tolist() == [[3.0, 0.0], [0.0, 7.0]]


def test_parameters_rebuild_the_trajectory():
    reach = rp.minimum_effort([0.0, 1.0], [0.3, 0.5], 0.6, order=3,
                              initial=[rp.natural, rp.weighted(0.0, 20.0)],
                              final=[0.0, rp.weighted([0.0, 0.1], normalized_weight=5.0)])
    again = getattr(rp, reach.model)(**reach.parameters)
    t = np.linspace(0, 0.6, 17)
    assert np.array_equal(reach(t, 2), again(t, 2))
    assert isinstance(reach, rp.BoundaryTrajectory) and isinstance(reach, rp.Trajectory)
    assert reach.dims == 2
    assert reach.boundary_weights["final[1]"] == 5.0
    assert reach.boundary_weights["initial[1]"] == pytest.approx(20.0 * 0.6**1, rel=1e-15)


def test_cost_equals_quadrature_of_criterion_26():
    """Round trip: cost() = 1/2 int (x^(n))^2 dt + penalties, by Gauss-Legendre quadrature."""
    duration = 0.8
    reach = rp.minimum_effort(rp.weighted(0.1, 2.0), 1.0, duration, order=4,
                              initial=[0.0, rp.weighted(0.5, 3.0), rp.natural],
                              final=[rp.weighted(0.2, 0.7), 0.0, rp.natural])
    nodes, weights = np.polynomial.legendre.leggauss(20)
    t = duration * (nodes + 1) / 2
    effort = 0.5 * duration / 2 * np.sum(weights * reach(t, 4) ** 2)
    penalties = 0.5 * (2.0 * (reach(0.0) - 0.1) ** 2 + 3.0 * (reach(0.0, 2) - 0.5) ** 2
                       + 0.7 * (reach(duration, 1) - 0.2) ** 2)
    assert reach.cost() == pytest.approx(effort + penalties, rel=1e-11)


def test_weighted_object_and_normalisation_helpers():
    entry = rp.weighted(0.0, 12.0)
    assert entry.normalized(3, 2, 0.5) == pytest.approx(6.0)
    assert rp.weighted(0.0, normalized_weight=6.0).physical(3, 2, 0.5) == pytest.approx(12.0)
    assert rp.normalize_weight(2.0, order=4, derivative=1, duration=0.5) == pytest.approx(2.0 * 0.5**5)
    w = rp.physical_weight(rp.normalize_weight(3.0, order=5, derivative=2, duration=0.7),
                           order=5, derivative=2, duration=0.7)
    assert w == pytest.approx(3.0, rel=1e-15)
    assert rp.normalize_weight(math.inf, order=3, derivative=2, duration=2.0) == math.inf
    assert repr(rp.natural) == "reachplan.natural"
    assert repr(entry) == "reachplan.weighted(0.0, 12.0)"
    assert entry == rp.weighted(0.0, 12.0) and hash(entry) == hash(rp.weighted(0.0, 12.0))
    with pytest.raises(AttributeError):
        entry.weight = 3.0
    import copy
    import pickle
    assert pickle.loads(pickle.dumps(rp.natural)) is rp.natural
    assert copy.deepcopy(rp.natural) is rp.natural
    assert pickle.loads(pickle.dumps(entry)) == entry


def test_plain_numbers_keep_the_fast_path():
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, 0.0])
    assert type(reach) is rp.Trajectory


def test_multi_axis_plans_are_per_axis_plans():
    """Axes are independent: a 2-axis plan (matrix weight with per-axis targets) equals the
    two 1-D plans."""
    W = [[2.0, 0.5], [0.5, 1.0]]
    both = rp.minimum_effort([0.0, 1.0], [0.3, 0.2], 0.7, order=4, initial=[0.0, rp.natural, 0.0],
                             final=rp.weighted_state([[0.1, -0.2], [0.0, 1.0]], W, orders=[1, 2]))
    t = np.linspace(0.0, 0.7, 15)
    for axis, (a, b, targets) in enumerate([(0.0, 0.3, [0.1, 0.0]), (1.0, 0.2, [-0.2, 1.0])]):
        single = rp.minimum_effort(a, b, 0.7, order=4, initial=[0.0, rp.natural, 0.0],
                                   final=rp.weighted_state(targets, W, orders=[1, 2]))
        for nu in range(4):
            assert np.max(np.abs(both(t, nu)[:, axis] - single(t, nu))) <= 1e-12 * (1 + np.abs(single(t, nu)).max())
    total = sum(rp.minimum_effort(a, b, 0.7, order=4, initial=[0.0, rp.natural, 0.0],
                                  final=rp.weighted_state(tg, W, orders=[1, 2])).cost()
                for a, b, tg in [(0.0, 0.3, [0.1, 0.0]), (1.0, 0.2, [-0.2, 1.0])])
    assert both.cost() == pytest.approx(total, rel=1e-12)
