"""The numerical contract at its edges (docs/accuracy.md, "Numerical contract").

Regression tests through the public API: derivative orders far beyond what a non-polynomial
profile supports, costs of every order over the documented durations against mpmath,
positions, derivative scales and time maps that float64 cannot represent, Beta shapes and
minimum-time requests outside the contract, and the one evaluation rule (outside the
movement, NaN times, the sign of zero) for every model.

References: ``tests/references.py`` (mpmath at 50 digits; recipes there).
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

import reachplan as rp
from reachplan.exceptions import IllConditionedError, InvalidArgumentError
from references import beta_derivative, rest_to_rest_cost


# ------------------------------------------------------------------- derivative order nu
def test_a_huge_derivative_order_of_a_fractional_profile_is_refused():
    """nu = 10**6 on order 3.5 ran for hours and returned NaN from nu ~ 160; the core now
    refuses nu above MAX_DERIVATIVE = 8 for non-polynomial profiles at once."""
    reach = rp.minimum_effort(0, 1, 1, order=3.5)
    for nu in (9, 160, 10**6):
        with pytest.raises(IllConditionedError) as caught:
            reach(0.5, nu)
        assert caught.value.argument == "nu"
        with pytest.raises(IllConditionedError):
            reach(np.linspace(0.0, 1.0, 5), nu)
    beta = rp.beta_profile(0.0, 2.0, 1.0, a=2.5, b=7.25)
    with pytest.raises(IllConditionedError):
        beta(0.3, 9)


@pytest.mark.parametrize("a, b", [(3.5, 3.5), (2.25, 6.5), (17.3, 40.9)])
def test_derivatives_up_to_the_limit_are_never_nan(a, b):
    reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
    t = np.concatenate([[-1.0, 0.0, 1e-300, 1e-9], np.linspace(0.01, 0.99, 21), [1 - 1e-9, 1.0, 2.0]])
    for nu in range(9):
        values = reach(t, nu)
        assert not np.any(np.isnan(values)), nu
        assert np.all(np.isfinite(values[4:-3])), nu


@pytest.mark.parametrize("a, b", [(3.5, 3.5), (5.75, 2.5), (21.5, 12.25), (40.5, 70.25), (99.5, 99.5)])
def test_higher_derivatives_inside_meet_the_contract(a, b):
    """nu = 4..8 on s in [0.01, 0.99] relative to their largest value there, against
    mpmath.diff of the Beta density (docs/accuracy.md, "Real (fractional) orders": 1e-12 /
    1e-11 for nu = 4, 5 and 1e-11 / 1e-9 for nu = 6..8, shapes up to 30 / up to 100)."""
    reach = rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
    s = np.linspace(0.01, 0.99, 13)
    wide = max(a, b) > 30
    for nu, tolerance in ((4, 1e-11 if wide else 1e-12), (6, 1e-9 if wide else 1e-11), (8, 1e-9 if wide else 1e-11)):
        expected = np.array([float(beta_derivative(a, b, x, nu)) for x in s])
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(reach(s, nu) - expected)) <= tolerance * scale, nu


def test_polynomial_profiles_take_any_derivative_order():
    """Beyond the degree every derivative is exactly 0.0 inside and outside, NaN at NaN."""
    t = np.array([-1.0, 0.0, 0.3, 1.0, 2.0, np.nan])
    for reach in (rp.minimum_jerk(0.0, 1.0, 1.0), rp.beta_profile(0.0, 1.0, 1.0, a=3, b=5),
                  rp.minimum_time(0.0, 1.0, order=3, max_control=1.0)):
        for nu in (40, 10**6, 2**62):
            values = reach(t, nu)
            assert np.all(values[:-1] == 0.0) and not np.any(np.signbit(values[:-1]))
            assert np.isnan(values[-1])
            assert reach(0.3, nu) == 0.0


# ------------------------------------------------------------------------------- costs
@pytest.mark.parametrize("duration", [1e-3, 1e-2, 0.1, 0.8, 1.0, 7.5, 100.0, 1e3])
def test_rest_to_rest_cost_of_every_order_against_mpmath(duration):
    """1e-13 relative for every order 1..MAX_ORDER where the cost is a float64; an
    IllConditionedError naming the duration where it overflows; gradual underflow below."""
    for distance in (1.0, 0.37):
        for n in range(1, rp.MAX_ORDER + 1):
            reach = rp.minimum_effort(0.0, distance, duration, order=n)
            expected = rest_to_rest_cost(n, distance, duration)
            if expected > mp.mpf(np.finfo(float).max):
                with pytest.raises(IllConditionedError) as caught:
                    reach.cost()
                assert caught.value.argument == "duration"
            elif expected < mp.mpf(np.finfo(float).tiny):
                assert reach.cost() == pytest.approx(float(expected), rel=1e-12, abs=2 * 5e-324)
            else:
                assert reach.cost() == pytest.approx(float(expected), rel=1e-13), (n, duration)


def test_the_cost_that_was_nan():
    # order 76 over 1000 s: 1/2 (151)! (150)! / (75!)^2 1000^-151 ~ 4.004e-145 (mpmath).
    reach = rp.minimum_effort(0.0, 1.0, 1000.0, order=76)
    assert reach.cost() == pytest.approx(float(rest_to_rest_cost(76, 1.0, 1000.0)), rel=1e-13)
    assert rp.minimum_effort(0.0, 1.0, 1000.0, order=52).cost() > 0.0


@pytest.mark.parametrize("a, b", [(3.5, 3.5), (1.0, 100.0), (57.25, 99.5), (100.0, 100.0)])
def test_beta_cost_across_the_shape_range(a, b):
    """1/2 L^2 / (T B(a, b)) to 1e-13 relative against mpmath.beta (shapes up to 100)."""
    reach = rp.beta_profile(0.0, 3.0, 0.25, a=a, b=b)
    with mp.workdps(50):
        expected = mp.mpf(3.0) ** 2 / (2 * mp.mpf(0.25) * mp.beta(a, b))
    assert reach.cost() == pytest.approx(float(expected), rel=1e-13)


# ------------------------------------------------------------- what float64 cannot hold
def test_overflowing_positions_and_scales_are_refused():
    with pytest.raises(InvalidArgumentError) as caught:
        rp.minimum_jerk(-1e308, 1e308, 1.0)
    assert caught.value.argument == "end"
    # The distance 2e307 is fine; its velocity scale 5 * 2e307 / 0.1 is not.
    with pytest.raises(IllConditionedError) as caught:
        rp.minimum_jerk(-1e307, 1e307, 0.1)
    assert caught.value.argument == "duration"
    reach = rp.minimum_jerk(-1e307, 1e307, 10.0)
    assert np.all(np.isfinite(reach(np.linspace(0.0, 10.0, 11), 1)))


def test_a_derivative_whose_scale_overflows_is_refused_at_evaluation():
    # 1 m in 1e-103 s: the acceleration's scale 20 / 1e-206 is a float64, the jerk's
    # 120 / 1e-309 is not.
    reach = rp.minimum_jerk(0.0, 1.0, 1e-103)
    assert np.all(np.isfinite(reach(np.linspace(0.0, 1e-103, 7), 2)))
    with pytest.raises(IllConditionedError) as caught:
        reach(0.5e-103, 3)
    assert caught.value.argument == "nu"


def test_a_time_map_that_cannot_resolve_the_movement_is_refused():
    # ulp(1e17) = 16 s: a 1 ms movement would end where it starts.
    with pytest.raises(IllConditionedError) as caught:
        rp.minimum_jerk(0.0, 1.0, 1e-3, start_time=1e17)
    assert caught.value.argument == "duration"
    # The rule: duration >= 2^20 ulp(|start_time| + duration) (1.19e-7 s at 1e3 s).
    assert rp.minimum_jerk(0.0, 1.0, 1e-6, start_time=1e3).end_time > 1e3
    with pytest.raises(IllConditionedError):
        rp.minimum_jerk(0.0, 1.0, 1e-7, start_time=1e3)
    with pytest.raises(IllConditionedError):
        rp.minimum_time(0.0, 1.0, order=3, max_control=1.0, start_time=1e17)


@pytest.mark.parametrize("shape", [100.5, 1e3, 1e10])
def test_beta_shapes_outside_the_contract_are_ill_conditioned(shape):
    """a = b = 1000 returned NaN everywhere, a = 1e6 zeros: shapes above 100 are refused."""
    for a, b, argument in ((shape, 2.0, "a"), (2.0, shape, "b")):
        with pytest.raises(IllConditionedError) as caught:
            rp.beta_profile(0.0, 1.0, 1.0, a=a, b=b)
        assert caught.value.argument == argument
    edge = rp.beta_profile(0.0, 1.0, 1.0, a=100.0, b=99.5)
    x = np.linspace(0.0, 1.0, 101)
    assert np.all(np.isfinite(edge(x))) and np.all(np.isfinite(edge(x, 1)))


def test_minimum_time_requests_that_float64_cannot_hold():
    # The minimal duration of a 5e-324 movement is subnormal: refused (was NaN and inf).
    with pytest.raises(IllConditionedError) as caught:
        rp.minimum_time(0.0, 5e-324, order=1, max_control=1.0)
    assert caught.value.argument == "duration"
    # |x^(30)| = max_control = 1e300 although duration^-30 overflows (was +-inf).
    reach = rp.minimum_time(0.0, 1e-300, order=30, max_control=1e300)
    t = reach.start_time + reach.duration * np.array([0.01, 0.3, 0.7, 0.99])
    control = reach(t, 30)
    assert np.allclose(np.abs(control), 1e300, rtol=1e-12, atol=0.0)


# ----------------------------------------------------------------- the evaluation rule
def _models():
    yield rp.minimum_jerk(-0.0, -1.0, 2.0, start_time=0.5)
    yield rp.minimum_effort([0.0, 1.0], [1.0, 1.0], 2.0, order=4, start_time=0.5)
    yield rp.minimum_effort(0.0, 1.0, 2.0, order=3, start_time=0.5, initial=[0.3, -1.0], final=[0.1, 2.0])
    yield rp.minimum_effort(0.0, 1.0, 2.0, order=3.5, start_time=0.5)
    yield rp.beta_profile([0.0, 2.0], [1.0, 2.0], 2.0, a=2.5, b=1.5, start_time=0.5)
    yield rp.minimum_time(0.0, 1.0, order=3, max_control=1.0, start_time=0.5)


@pytest.mark.parametrize("reach", list(_models()), ids=lambda r: f"{r.model}-{r.dims}")
def test_one_rule_outside_at_nan_and_for_the_sign_of_zero(reach):
    t0, t1 = reach.start_time, reach.end_time
    t = np.array([-np.inf, t0 - 1.0, t0, 0.5 * (t0 + t1), t1, t1 + 1.0, np.inf, np.nan])
    for nu in range(4):
        values = np.asarray(reach(t, nu), dtype=float).reshape(len(t), -1)
        assert np.all(np.isnan(values[-1]))
        if nu == 0:
            assert np.array_equal(values[0], values[1]) and np.array_equal(values[1], values[2])
            assert np.array_equal(values[4], values[5]) and np.array_equal(values[5], values[6])
        else:
            assert np.all(values[[0, 1, 5, 6]] == 0.0)
        # No output is -0.0.
        finite = values[:-1]
        assert not np.any((finite == 0.0) & np.signbit(finite)), nu
        # The point path gives the same bits as the array path.
        for i, x in enumerate(t):
            point = np.asarray(reach(float(x), nu), dtype=float).reshape(-1)
            assert point.tobytes() == values[i].tobytes(), (nu, x)
