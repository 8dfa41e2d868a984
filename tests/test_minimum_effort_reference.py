"""The minimum-effort family (paper Section II) against independent references.

Every expected value comes from :mod:`references` (mpmath at 50 digits, exact rationals) or
from an exact formula written here; the tolerances are the accuracy contract of
docs/accuracy.md, where the measured errors behind them are listed.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BPoly

import reachplan as rp
from references import (
    HermitePolynomial,
    beta_derivative,
    rest_to_rest_cost,
    table1_peak_velocity,
)

EPS = np.finfo(float).eps

# The accuracy contract (docs/accuracy.md).
REST_POSITION = 1e-14  # |x - x_ref| <= REST_POSITION * L, integer orders 1..100
REST_DERIVATIVE = 1e-13  # |x^(nu) - ref| <= REST_DERIVATIVE * M_nu, nu = 1..3
STATE_TOLERANCE = 1e-12  # general boundary states, orders 1..12, relative to M_nu
STATE_INTERIOR_HIGH = 1e-10  # orders 13..20, inside the interval, relative to M_nu
BETA_POSITION = 1e-12  # fractional / Beta profiles, a, b in [1, 30], relative to L
BETA_DERIVATIVE = 1e-12  # fractional / Beta profiles, nu = 1, 2, relative to M_nu
COST_TOLERANCE = 1e-13  # relative

# Normalised times: a uniform grid plus points close to both ends.
S_GRID = np.concatenate([np.linspace(0.0, 1.0, 41), [1e-9, 1e-5, 1e-3, 1 - 1e-3, 1 - 1e-5]])


def _reference_array(function, points):
    return np.array([float(function(p)) for p in points])


# ------------------------------------------------------------------------------- Table I, eq. 25
@pytest.mark.parametrize("n", range(1, 13))
def test_table1_minimum_effort_column(n):
    """xbar'(1/2) = (2n-1)! / ((n-1)!^2 4^(n-1)): 1, 1.5, 1.875, 2.1875, ... (exact rational)."""
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=n)
    assert abs(reach(0.5, 1) - float(table1_peak_velocity(n))) <= 1e-12
    # The paper's printed digits (Table I) for the first orders.
    printed = {1: 1.0, 2: 1.5, 3: 1.875, 4: 2.188, 5: 2.461, 6: 2.707}
    if n in printed:
        assert round(reach(0.5, 1), 3) == printed[n]


def test_table1_in_physical_units_scales_as_distance_over_duration():
    reach = rp.minimum_effort(0.2, 0.5, 0.8, order=4, start_time=1.0)
    expected = float(table1_peak_velocity(4)) * 0.3 / 0.8
    assert abs(reach.peak_speed - expected) <= 1e-13 * expected
    assert abs(reach.peak_speed_time - 1.4) <= 1e-12


def test_equation_25_minimum_jerk_polynomial_exactly():
    """x(s) = 10 s^3 - 15 s^4 + 6 s^5 (eq. 25) and all its derivatives, from sympy at exact
    rational points (the grid values are dyadic, so s is exact in float64)."""
    s = sympy.symbols("s")
    polynomial = 10 * s**3 - 15 * s**4 + 6 * s**5
    reach = rp.minimum_jerk(0.0, 1.0, 1.0)
    points = [Fraction(k, 64) for k in range(65)]
    t = np.array([float(p) for p in points])
    for nu in range(0, 8):
        derivative = sympy.diff(polynomial, s, nu)
        expected = np.array([float(derivative.subs(s, sympy.Rational(p.numerator, p.denominator)))
                             for p in points])
        scale = max(1.0, float(np.max(np.abs(expected))))
        assert np.max(np.abs(reach(t, nu) - expected)) <= 8 * EPS * scale, nu
    # Peak velocity 15/8 L/T (eq. 25), in physical units.
    assert rp.minimum_jerk(1.0, 3.0, 4.0)(2.0, 1) == pytest.approx(15 / 8 * 2 / 4, rel=4 * EPS)


# ------------------------------------------------------------------- I_s(n, n) against mpmath
@pytest.mark.parametrize("n", list(range(1, 31)) + [35, 40, 60, 100])
def test_rest_to_rest_is_the_regularized_incomplete_beta(n):
    """Position and derivatives 1..3 of order n against mpmath.betainc / mp.diff of the density."""
    distance, duration = 1.0, 1.0
    reach = rp.minimum_effort(0.0, distance, duration, order=n)
    position = _reference_array(lambda x: beta_derivative(n, n, x, 0), S_GRID)
    assert np.max(np.abs(reach(S_GRID, 0) - position)) <= REST_POSITION * distance
    for nu in (1, 2, 3):
        expected = _reference_array(lambda x: beta_derivative(n, n, x, nu), S_GRID)
        scale = np.max(np.abs(expected)) or 1.0
        assert np.max(np.abs(reach(S_GRID, nu) - expected)) <= REST_DERIVATIVE * scale, nu


def test_rest_to_rest_physical_units():
    """x(t) = x0 + L I_s(n, n), s = (t - t0)/T, and x^(nu) = L/T^nu times the profile's."""
    n, x0, x1, t0, T = 5, -0.3, 0.9, 2.5, 0.7
    reach = rp.minimum_effort(x0, x1, T, order=n, start_time=t0)
    s = np.linspace(0.0, 1.0, 9)
    t = t0 + T * s
    for nu in range(4):
        expected = np.array([float(beta_derivative(n, n, x, nu)) for x in s]) * (x1 - x0) / T**nu
        if nu == 0:
            expected += x0
        assert np.allclose(reach(t, nu), expected, rtol=1e-13, atol=1e-13 * abs(x1 - x0) / T**nu)


# ------------------------------------------------------------- fractional and asymmetric Beta
@pytest.mark.parametrize("order", [1.25, 2.5, 3.25, 3.5, 3.75, 7.5])
def test_fractional_order_is_the_beta_profile(order):
    reach = rp.minimum_effort(0.0, 2.0, 1.0, order=order)
    inside = S_GRID[(S_GRID > 0) & (S_GRID < 1)]
    position = 2.0 * _reference_array(lambda x: beta_derivative(order, order, x, 0), S_GRID)
    assert np.max(np.abs(reach(S_GRID) - position)) <= BETA_POSITION * 2.0
    for nu in (1, 2):
        expected = 2.0 * _reference_array(lambda x: beta_derivative(order, order, x, nu), inside)
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(reach(inside, nu) - expected)) <= BETA_DERIVATIVE * scale


@pytest.mark.parametrize("a, b", [(3.5, 3.5), (7.15, 8.38), (8.84, 3.48), (2.2, 5.1)])
def test_beta_higher_derivatives_inside(a, b):
    """Derivatives 3..5 of Beta profiles on s in [0.01, 0.99] (measured <= 1e-13 of M_nu)."""
    s = np.linspace(0.01, 0.99, 15)
    reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
    for nu in (3, 4, 5):
        expected = _reference_array(lambda x: beta_derivative(a, b, x, nu), s)
        assert np.max(np.abs(reach(s, nu) - expected)) <= BETA_DERIVATIVE * np.max(
            np.abs(expected)), nu


shape = st.floats(1.0, 10.0, allow_nan=False)


@settings(derandomize=True, deadline=None, max_examples=25)
@given(a=shape, b=shape)
def test_beta_profile_against_mpmath(a, b):
    s = np.array([0.0, 0.013, 0.1, 0.37, 0.5, 0.81, 0.999, 1.0])
    inside = s[1:-1]
    reach = rp.beta_profile(1.0, 4.0, 2.0, a=a, b=b)
    position = 1.0 + 3.0 * _reference_array(lambda x: beta_derivative(a, b, x, 0), s)
    assert np.max(np.abs(reach(2.0 * s) - position)) <= BETA_POSITION * 3.0
    velocity = 3.0 / 2.0 * _reference_array(lambda x: beta_derivative(a, b, x, 1), inside)
    assert np.max(np.abs(reach(2.0 * inside, 1) - velocity)) <= BETA_DERIVATIVE * np.max(
        np.abs(velocity))


@settings(derandomize=True, deadline=None, max_examples=15)
@given(a=st.floats(1.0, 10.0))
def test_fractional_order_drawn_against_mpmath(a):
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=a)
    s = np.array([0.02, 0.25, 0.5, 0.7, 0.97])
    expected = _reference_array(lambda x: beta_derivative(a, a, x, 0), s)
    assert np.max(np.abs(reach(s) - expected)) <= BETA_POSITION


def test_beta_profile_wide_shapes_against_mpmath():
    """statrs' regularized incomplete Beta over a, b in [1, 30] (measured 1.6e-13 at worst)."""
    rng = np.random.default_rng(7)
    s = np.array([1e-4, 0.05, 0.2, 0.45, 0.6, 0.9, 1 - 1e-4])
    for a, b in rng.uniform(1.0, 30.0, size=(12, 2)):
        reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
        expected = _reference_array(lambda x: beta_derivative(a, b, x, 0), s)
        assert np.max(np.abs(reach(s) - expected)) <= BETA_POSITION, (a, b)


@pytest.mark.parametrize("a, b", [(3, 5), (2, 7), (4, 4), (1, 3)])
def test_integer_beta_profile_is_the_hermite_polynomial(a, b):
    """Eq. 18: I_s(a, b) is the degree a+b-1 polynomial with x(0)=0, x^(j)(0)=0, j<a,
    x(1)=1, x^(j)(1)=0, j<b. scipy's BPoly.from_derivatives is the independent construction."""
    reference = BPoly.from_derivatives([0.0, 1.0], [[0.0] * a, [1.0] + [0.0] * (b - 1)])
    reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
    s = np.linspace(0, 1, 33)
    for nu in range(3):
        expected = reference(s, nu)
        assert np.max(np.abs(reach(s, nu) - expected)) <= 1e-13 * max(1, np.max(np.abs(expected)))


@settings(derandomize=True, deadline=None, max_examples=40)
@given(a=st.floats(1.0, 10.0), b=st.floats(1.0, 10.0), start_time=st.floats(-1e3, 1e3),
       duration=st.floats(1e-3, 1e3))
def test_beta_peak_speed_time(a, b, start_time, duration):
    """The speed peaks at s = (a - 1)/(a + b - 2) (the mode of the Beta density)."""
    if a + b <= 2.0 + 1e-9:
        return
    reach = rp.beta_profile(0.0, 1.0, duration, a=a, b=b, start_time=start_time)
    mode = (a - 1.0) / (a + b - 2.0)
    expected = start_time + duration * mode
    assert abs(reach.peak_speed_time - expected) <= 1e-9 * duration + 4 * EPS * abs(start_time)
    peak = float(beta_derivative(a, b, mode, 1)) / duration if 0 < mode < 1 else None
    if peak is not None:
        assert reach.peak_speed == pytest.approx(peak, rel=1e-12)


def test_fractional_derivatives_at_the_ends():
    """For non-integer a, derivatives of order nu > a are singular at the ends: the core
    returns the one-sided limit +-inf (sign of the leading term of the density's derivative),
    never NaN, and an axis that does not move stays exactly 0."""
    a = 3.5
    reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=a)
    # nu <= a: finite, and equal to the (zero) one-sided limit.
    for nu in (1, 2, 3):
        assert reach(0.0, nu) == 0.0 and reach(1.0, nu) == 0.0
    # nu > a: d^(nu-1) s^(a-1) / ds^(nu-1) ~ (a-1)(a-2)...(a-nu+1) s^(a-nu).
    for nu in (4, 5, 6, 7):
        leading = math.prod(a - 1 - j for j in range(nu - 1))
        assert reach(0.0, nu) == math.copysign(math.inf, leading)
        # At s = 1 the symmetric profile gives x^(nu)(1) = (-1)^(nu+1) x^(nu)(0).
        assert reach(1.0, nu) == (-1) ** (nu + 1) * reach(0.0, nu)
        assert np.isfinite(reach(1e-3, nu)) and np.sign(reach(1e-3, nu)) == np.sign(leading)
    planar = rp.beta_profile([0.0, 2.0], [1.0, 2.0], 1.0, a=a, b=1.5)
    values = planar(np.array([0.0, 1.0]), 5)
    assert np.all(values[:, 1] == 0.0)
    assert np.all(np.isinf(values[:, 0]))


# --------------------------------------------------------------- general boundary states, eq. 5
def _random_states(rng, order, distance, duration):
    """Boundary derivatives 1..order-1 of the natural size L / T^i."""
    initial = [float(rng.normal() * distance / duration**i) for i in range(1, order)]
    final = [float(rng.normal() * distance / duration**i) for i in range(1, order)]
    return initial, final


def _check_against_hermite(order, seed, interior_tolerance):
    rng = np.random.default_rng(seed)
    duration = float(10 ** rng.uniform(-1, 1))
    start, end = float(rng.normal()), float(rng.normal() * 10)
    initial, final = _random_states(rng, order, abs(end - start), duration)
    reach = rp.minimum_effort(start, end, duration, order=order, initial=initial, final=final)
    reference = HermitePolynomial([start] + initial, [end] + final, duration)
    t = duration * np.linspace(0.0, 1.0, 33)
    for nu in range(0, 2 * order):
        expected = np.array([float(reference(x, nu)) for x in t])
        scale = np.max(np.abs(expected))  # M_nu of the contract
        got = reach(t, nu)
        # Boundary conditions (nu < order) at both ends, and the whole curve.
        assert abs(got[0] - expected[0]) <= STATE_TOLERANCE * scale, (nu, "start")
        assert abs(got[-1] - expected[-1]) <= STATE_TOLERANCE * scale, (nu, "end")
        assert np.max(np.abs(got - expected)) <= interior_tolerance * scale, nu
    # The cost against mpmath quadrature of the squared n-th derivative.
    effort = float(reference.effort())
    assert abs(reach.cost() - effort) <= COST_TOLERANCE * effort
    return reach, initial, final, start, end


@pytest.mark.parametrize("order", range(1, 13))
@pytest.mark.parametrize("seed", [0, 1])
def test_boundary_states_match_independent_hermite_construction(order, seed):
    reach, initial, final, start, end = _check_against_hermite(order, seed, STATE_TOLERANCE)
    # And the boundary conditions against the requested values directly (tight: they are
    # the first Bernstein coefficient of each derivative, rounded once).
    for nu, (v0, v1) in enumerate(zip([start] + initial, [end] + final)):
        assert reach(reach.start_time, nu) == pytest.approx(v0, rel=1e-13, abs=1e-300)
        assert reach(reach.end_time, nu) == pytest.approx(v1, rel=1e-13, abs=1e-300)


@pytest.mark.parametrize("order", [14, 17, 20])
def test_boundary_states_high_orders(order):
    """Orders 13..20: boundary values to 1e-12 M_nu, interior to 1e-10 M_nu (docs)."""
    _check_against_hermite(order, 3, STATE_INTERIOR_HIGH)


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_boundary_states_match_scipy_bpoly(order):
    """A second, double-precision construction: scipy.interpolate.BPoly.from_derivatives."""
    rng = np.random.default_rng(order)
    initial, final = _random_states(rng, order, 1.0, 2.0)
    reach = rp.minimum_effort(0.5, 1.5, 2.0, order=order, initial=initial, final=final)
    reference = BPoly.from_derivatives([0.0, 2.0], [[0.5] + initial, [1.5] + final])
    t = np.linspace(0.0, 2.0, 57)
    for nu in range(order + 1):
        expected = reference(t, nu)
        assert np.max(np.abs(reach(t, nu) - expected)) <= 1e-11 * np.max(np.abs(expected)), nu


def test_minimum_effort_boundary_states_is_optimal_among_perturbations():
    """The cost of the optimum is below that of admissible perturbations (same boundary data):
    adding c s^n (1-s)^n never lowers 1/2 int (x^(n))^2 (a round trip of optimality)."""
    n, T = 3, 1.5
    reach = rp.minimum_effort(0.0, 1.0, T, order=n, initial=[0.4, -1.0], final=[0.2, 0.3])
    base = HermitePolynomial([0.0, 0.4, -1.0], [1.0, 0.2, 0.3], T)
    s = sympy.symbols("s")
    with mp.workdps(30):
        for c in (-1.0, 0.1, 2.0):
            bump = sympy.lambdify(s, sympy.diff(c * s**n * (1 - s) ** n, s, n), "mpmath")
            perturbed = mp.quad(lambda t: (base(t, n) + bump(t / T) / T**n) ** 2, [0, T]) / 2
            assert reach.cost() < perturbed


# ------------------------------------------------------------------------------------- costs
@pytest.mark.parametrize("n", [1, 2, 3, 4, 7, 12, 20, 30, 40, 100])
def test_rest_to_rest_cost_closed_form(n):
    distance, duration = 0.37, 0.8
    reach = rp.minimum_effort(1.0, 1.0 + distance, duration, order=n)
    expected = float(rest_to_rest_cost(n, distance, duration))
    if math.isinf(expected):  # n = 100: ~1e419, beyond float64 (docs/accuracy.md)
        with pytest.raises(rp.exceptions.IllConditionedError):
            reach.cost()
        return
    assert reach.cost() == pytest.approx(expected, rel=COST_TOLERANCE)


def test_rest_to_rest_cost_of_a_planar_movement_sums_the_axes():
    reach = rp.minimum_effort([0.0, 0.0], [0.3, 0.4], 1.0, order=3)
    assert reach.cost() == pytest.approx(float(rest_to_rest_cost(3, 0.5, 1.0)), rel=1e-15)
    # 720 / 2 L^2 / T^5 for minimum jerk.
    assert reach.cost() == pytest.approx(360 * 0.25, rel=1e-15)


@pytest.mark.parametrize("a, b", [(3.5, 3.5), (2.25, 6.0), (1.0, 1.0), (9.75, 1.5)])
def test_beta_cost_closed_form(a, b):
    """1/2 L^2 / (T B(a, b)), the weighted-velocity criterion the profile minimises, against
    mpmath.beta and against mpmath quadrature of xdot^2 / (s^(a-1) (1-s)^(b-1))."""
    distance, duration = 2.0, 0.5
    reach = rp.beta_profile(0.0, distance, duration, a=a, b=b)
    with mp.workdps(30):
        closed = distance**2 / (2 * duration * mp.beta(a, b))
        density = lambda x: x ** (a - 1) * (1 - x) ** (b - 1) / mp.beta(a, b)  # noqa: E731
        quadrature = mp.quad(lambda x: (distance * density(x)) ** 2
                             / (x ** (a - 1) * (1 - x) ** (b - 1)), [0, 0.5, 1]) / (2 * duration)
    assert reach.cost() == pytest.approx(float(closed), rel=1e-13)
    assert float(closed) == pytest.approx(float(quadrature), rel=1e-12)
    if a == b and a != int(a):
        assert rp.minimum_effort(0.0, distance, duration, order=a).cost() == pytest.approx(
            float(closed), rel=1e-13)


def test_boundary_state_orders_above_the_contract_are_ill_conditioned():
    limit = rp.MAX_BOUNDARY_STATE_ORDER
    assert limit == 20
    rp.minimum_effort(0.0, 1.0, 1.0, order=limit, initial=[1.0])
    with pytest.raises(rp.IllConditionedError) as info:
        rp.minimum_effort(0.0, 1.0, 1.0, order=limit + 1, initial=[1.0])
    assert info.value.argument == "order" and "21" in str(info.value)
    # Rest to rest (explicit zeros) stays available up to MAX_ORDER.
    rest = rp.minimum_effort(0.0, 1.0, 1.0, order=60, initial=[0.0, 0.0], final=[0.0])
    assert rest(0.5) == pytest.approx(0.5, abs=1e-15)
