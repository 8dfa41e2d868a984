"""The Trajectory object: derivative consistency, shapes, outside-interval behaviour, NaN,
immutability, sampling, and seeded property tests over the documented ranges
(docs/accuracy.md)."""

from __future__ import annotations

import math
from fractions import Fraction
from math import factorial

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import reachplan as rp

EPS = np.finfo(float).eps


def _models():
    return {
        "minimum_jerk": rp.minimum_jerk(0.1, 0.6, 0.8, start_time=0.3),
        "order_7_states": rp.minimum_effort(0.0, 1.0, 1.2, order=7, initial=[0.5, -2.0, 1.0],
                                            final=[0.1, 0.0, 3.0, -1.0]),
        "beta_2.5_4": rp.beta_profile(-1.0, 1.0, 0.6, a=2.5, b=4.0),
        "fractional_3.5": rp.minimum_effort(0.0, 0.25, 0.5, order=3.5, start_time=-1.0),
    }


# --------------------------------------------------------------------- derivative consistency
@pytest.mark.parametrize("name", list(_models()))
@pytest.mark.parametrize("nu", [1, 2, 3])
def test_derivative_integrates_back(name, nu):
    """traj(t2, nu-1) - traj(t1, nu-1) equals scipy.integrate.quad of traj(t, nu) over [t1, t2]
    (quad's own error is far below the tolerance: epsabs/epsrel 1e-14 on smooth integrands)."""
    reach = _models()[name]
    t0, T = reach.start_time, reach.duration
    grid = t0 + T * np.array([0.0, 0.07, 0.3, 0.5, 0.72, 0.95, 1.0])
    if name.startswith(("beta", "fractional")):
        grid = grid[1:-1]  # high derivatives of non-integer shapes are singular at the ends
    scale = np.max(np.abs(reach(t0 + T * np.linspace(0.01, 0.99, 199), nu))) * T
    for t1, t2 in zip(grid[:-1], grid[1:]):
        integral, error = quad(lambda t: reach(t, nu), t1, t2, epsabs=1e-14 * scale,
                               epsrel=1e-14, limit=200)
        difference = reach(t2, nu - 1) - reach(t1, nu - 1)
        assert abs(difference - integral) <= 1e-12 * scale, (t1, t2)


@pytest.mark.parametrize("name", list(_models()))
def test_derivative_matches_centered_differences(name):
    """Centered differences with step h = 1e-4 T: truncation h^2/6 |x'''| plus rounding
    eps |x| / h; the tolerance 1e-6 of the derivative's scale bounds both with margin."""
    reach = _models()[name]
    t0, T = reach.start_time, reach.duration
    t = t0 + T * np.linspace(0.05, 0.95, 19)
    h = 1e-4 * T
    for nu in (1, 2):
        estimate = (reach(t + h, nu - 1) - reach(t - h, nu - 1)) / (2 * h)
        scale = np.max(np.abs(reach(t, nu)))
        assert np.max(np.abs(estimate - reach(t, nu))) <= 1e-6 * scale


# ----------------------------------------------------------------------- multi-dimensional
@pytest.mark.parametrize("dims", [2, 3, 5])
@pytest.mark.parametrize("shape", [(), (7,), (3, 4)])
def test_output_shapes(dims, shape):
    rng = np.random.default_rng(dims)
    start, end = rng.normal(size=dims), rng.normal(size=dims)
    reach = rp.minimum_effort(start, end, 2.0, order=4)
    t = rng.uniform(0, 2, size=shape)
    for nu in (0, 1, 5):
        assert reach(t, nu).shape == shape + (dims,)
    assert reach(1.0).shape == (dims,)
    one_d = rp.minimum_effort(0.0, 1.0, 2.0)
    assert np.shape(one_d(t)) == shape
    assert isinstance(one_d(1.0), float) and isinstance(one_d(np.float64(1.0)), float)
    assert isinstance(one_d(1), float)
    assert reach.dims == dims and one_d.dims == 1


@pytest.mark.parametrize("dims", [2, 3, 5])
def test_straight_line_with_a_shared_profile(dims):
    rng = np.random.default_rng(10 + dims)
    start, end = rng.normal(size=dims), rng.normal(size=dims) * 3
    reach = rp.minimum_effort(start, end, 0.9, order=3, start_time=0.2)
    scalar = rp.minimum_effort(0.0, 1.0, 0.9, order=3, start_time=0.2)
    t = 0.2 + 0.9 * np.linspace(0, 1, 23)
    expected = start + np.outer(scalar(t), end - start)
    assert np.allclose(reach(t), expected, rtol=0, atol=1e-14 * np.max(np.abs(end - start)) + 1e-15)
    velocity = np.outer(scalar(t, 1), end - start)
    assert np.allclose(reach(t, 1), velocity, rtol=0, atol=1e-13 * np.max(np.abs(velocity)))
    assert np.array_equal(reach.start, start) and np.allclose(reach.end, end, atol=1e-15)
    assert reach.distance == pytest.approx(np.linalg.norm(end - start), rel=1e-15)
    # Planar cost = sum over axes (closed form).
    n = 3
    closed = factorial(2 * n - 1) * factorial(2 * n - 2) / factorial(n - 1) ** 2
    assert reach.cost() == pytest.approx(0.5 * np.sum((end - start) ** 2) * closed * 0.9 ** -5,
                                         rel=1e-14)


def test_boundary_state_entries_broadcast_to_every_axis():
    start, end = [0.0, 1.0, -2.0], [1.0, 3.0, 0.5]
    reach = rp.minimum_effort(start, end, 1.5, order=4, initial=[0.5, [1.0, 0.0, -1.0]],
                              final=[-0.2])
    t = np.linspace(0, 1.5, 11)
    for d in range(3):
        axis = rp.minimum_effort(start[d], end[d], 1.5, order=4,
                                 initial=[0.5, [1.0, 0.0, -1.0][d]], final=[-0.2])
        for nu in range(4):
            assert np.allclose(reach(t, nu)[:, d], axis(t, nu), rtol=0, atol=1e-14 * 100)
    assert np.allclose(reach(0.0, 1), 0.5) and np.allclose(reach(0.0, 2), [1.0, 0.0, -1.0])
    assert np.allclose(reach(1.5, 1), -0.2) and np.allclose(reach(1.5, 2), 0.0, atol=1e-12)
    # A scalar start with a vector end broadcasts too.
    assert rp.minimum_effort(0.0, [1.0, 2.0], 1.0).dims == 2


def test_out_argument():
    reach = rp.minimum_effort([0.0, 1.0], [1.0, 0.0], 1.0)
    t = np.linspace(0, 1, 6).reshape(2, 3)
    out = np.empty((2, 3, 2))
    result = reach(t, 1, out=out)
    assert result is out
    assert np.array_equal(out, reach(t, 1))
    one_d = rp.minimum_effort(0.0, 1.0, 1.0)
    out1 = np.full(6, np.nan)
    one_d(np.linspace(0, 1, 6), out=out1)
    assert np.array_equal(out1, one_d(np.linspace(0, 1, 6)))
    for bad in (np.empty((2, 3)), np.empty((2, 3, 2), dtype=np.float32),
                np.empty((2, 3, 2, 1)), np.empty((3, 2, 2)).transpose(1, 0, 2), [0.0] * 12):
        with pytest.raises(rp.InvalidArgumentError) as info:
            reach(t, 0, out=bad)
        assert info.value.argument == "out"


# ------------------------------------------------------------------- outside the interval, NaN
@pytest.mark.parametrize("name", list(_models()))
def test_holds_the_boundary_state_outside(name):
    reach = _models()[name]
    t0, t1 = reach.start_time, reach.end_time
    before = np.array([t0 - 1e3, t0 - 1.0, np.nextafter(t0, -np.inf)])
    after = np.array([np.nextafter(t1, np.inf), t1 + 0.5, t1 + 1e6])
    assert np.all(reach(before) == reach(t0)) and np.all(reach(after) == reach(t1))
    for nu in (1, 2, 3, 6):
        assert np.all(reach(before, nu) == 0.0) and np.all(reach(after, nu) == 0.0)
    assert reach(-np.inf) == reach(t0) and reach(np.inf) == reach(t1)


def test_non_rest_movement_jumps_to_zero_derivatives_outside():
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[2.0], final=[1.0])
    assert reach(1.0, 1) == pytest.approx(1.0, rel=1e-14)
    assert reach(1.0 + 1e-12, 1) == 0.0 and reach(-1e-12, 1) == 0.0
    assert reach(0.0, 1) == 2.0 and reach(2.0) == reach(1.0)


@pytest.mark.parametrize("name", list(_models()))
def test_nan_time_gives_nan(name):
    reach = _models()[name]
    t = np.array([np.nan, reach.start_time + 0.5 * reach.duration, np.nan])
    for nu in (0, 1, 2, 4):
        values = reach(t, nu)
        assert np.isnan(values[0]) and np.isnan(values[2]) and np.isfinite(values[1])
        assert math.isnan(reach(float("nan"), nu))
    # The top derivative is a constant polynomial: still NaN at a NaN time.
    for order in (1, 3):
        constant = rp.minimum_effort(0.0, 1.0, 1.0, order=order)
        assert math.isnan(constant(float("nan"), 2 * order - 1))
        assert np.isnan(constant(np.array([np.nan, 0.5]), 2 * order - 1)[0])
    planar = rp.minimum_effort([0.0, 1.0, 2.0], [1.0, 1.0, 0.0], 1.0)
    for nu in (0, 1, 3):
        assert np.all(np.isnan(planar(np.nan, nu))) and np.all(np.isnan(planar([np.nan], nu)))


def test_stationary_axis_stays_constant():
    reach = rp.minimum_effort([0.0, 2.0], [1.0, 2.0], 1.0, order=3)
    t = np.linspace(-1, 2, 31)
    assert np.all(reach(t)[:, 1] == 2.0)
    for nu in (1, 2, 3):
        assert np.all(reach(t, nu)[:, 1] == 0.0)


# ------------------------------------------------------------------ immutability and sampling
def test_immutable():
    reach = rp.minimum_jerk(0.0, 1.0, 1.0)
    for name in ("duration", "start_time", "start", "_core", "anything"):
        with pytest.raises(AttributeError):
            setattr(reach, name, 2.0)
    with pytest.raises(AttributeError):
        del reach.duration
    with pytest.raises(TypeError):
        reach.parameters["duration"] = 3.0
    planar = rp.minimum_jerk([0.0, 0.0], [1.0, 1.0], 1.0)
    with pytest.raises(ValueError):
        planar.start[0] = 5.0
    assert planar.start[0] == 0.0


def test_attributes():
    reach = rp.minimum_effort(0.2, 0.7, 0.5, order=4, start_time=1.0)
    assert (reach.start_time, reach.duration, reach.end_time) == (1.0, 0.5, 1.5)
    assert reach.start == 0.2 and reach.end == pytest.approx(0.7, abs=1e-16)
    assert reach.model == "minimum_effort" and reach.parameters["order"] == 4
    assert "d^4 x / dt^4" in reach.criterion
    assert reach.peak_velocity == pytest.approx(reach.peak_speed, rel=1e-15)


@pytest.mark.parametrize("rate, count", [(10.0, 6), (3.0, 3), (7.3, 5), (1000.0, 501)])
def test_sample_times_end_with_the_end_time(rate, count):
    reach = rp.minimum_jerk(0.0, 1.0, 0.5, start_time=2.0)
    t = reach.sample_times(rate)
    assert t[0] == 2.0 and t[-1] == reach.end_time and len(t) == count
    assert np.all(np.diff(t) > 0) and np.all(np.diff(t) <= 1 / rate * (1 + 1e-12))


def test_sample_and_dataframe_columns():
    reach = rp.minimum_jerk(0.0, 1.0, 0.5)
    table = reach.sample(100.0)
    assert list(table) == ["time", "position", "velocity", "acceleration", "jerk"]
    assert np.array_equal(table["velocity"], reach(table["time"], 1))
    frame = reach.to_dataframe(100.0, max_derivative=1)
    assert list(frame.columns) == ["time", "position", "velocity"]
    assert frame["time"].iloc[-1] == 0.5 and len(frame) == 51
    planar = rp.minimum_jerk([0.0, 0.0], [1.0, 2.0], 0.5).to_dataframe(10.0, max_derivative=0)
    assert list(planar.columns) == ["time", "position_x", "position_y"]
    five = rp.minimum_jerk(np.zeros(5), np.ones(5), 0.5).to_dataframe(10.0, max_derivative=1)
    assert list(five.columns) == ["time"] + [f"position_{i}" for i in range(5)] + [
        f"velocity_{i}" for i in range(5)]
    assert np.allclose(five["position_4"], planar["position_x"])


# --------------------------------------------------------------- property tests (contract)
orders = st.integers(1, 30)
durations = st.floats(1e-3, 1e3)
start_times = st.floats(-1e3, 1e3)
magnitudes = st.floats(-6, 6).map(lambda e: 10.0**e)
signs = st.sampled_from([-1.0, 1.0])
starts = st.floats(-1e3, 1e3)


def _peak_speed_exact(n):
    return float(Fraction(factorial(2 * n - 1), factorial(n - 1) ** 2 * 4 ** (n - 1)))


def _time_budget(start_time, duration, distance, n):
    """Position error caused by rounding the evaluation time itself (|t| eps times the peak
    speed), which no implementation can avoid."""
    return 4 * EPS * (abs(start_time) + duration) * _peak_speed_exact(n) * distance / duration


@settings(derandomize=True, deadline=None, max_examples=120)
@given(n=orders, duration=durations, start_time=start_times, magnitude=magnitudes, sign=signs,
       start=starts)
def test_rest_to_rest_properties(n, duration, start_time, magnitude, sign, start):
    distance = sign * magnitude
    end = start + distance
    reach = rp.minimum_effort(start, end, duration, order=n, start_time=start_time)
    L = abs(end - start)  # the distance as represented
    t0, t1 = reach.start_time, reach.end_time
    position_tolerance = 1e-14 * L + 4 * EPS * max(abs(start), abs(end)) \
        + _time_budget(start_time, duration, L, n)
    # Boundary conditions: positions and derivatives 1..n-1 at both ends.
    assert reach(t0) == start
    assert abs(reach(t1) - end) <= 4 * EPS * max(abs(start), abs(end))
    for nu in range(1, n):
        # Exactly zero: the first and last Bernstein coefficients of these derivatives are 0,
        # and start_time / end_time map to s = 0 / s = 1 exactly.
        assert reach(t0, nu) == 0.0 and reach(t1, nu) == 0.0
    # Monotone to rounding and symmetric: x(t0 + T - tau) - start = L - (x(t0 + tau) - start).
    s = np.linspace(0.0, 1.0, 101)
    x = reach(t0 + duration * s)
    steps = np.diff(x) * np.sign(distance)
    assert np.all(steps >= -position_tolerance)
    mirrored = reach(t0 + duration * (1.0 - s))
    assert np.max(np.abs((mirrored - start) - (end - start - (x - start)))) \
        <= 2 * position_tolerance
    # Peak speed at the midpoint with Table I's value.
    assert abs(reach.peak_speed_time - (t0 + duration / 2)) <= 1e-9 * duration \
        + 4 * EPS * abs(t0) or n == 1
    expected_peak = _peak_speed_exact(n) * L / duration
    assert reach.peak_speed == pytest.approx(expected_peak, rel=1e-12)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(n=st.integers(1, 12), duration=durations, start_time=start_times, magnitude=magnitudes,
       data=st.data())
def test_boundary_state_properties(n, duration, start_time, magnitude, data):
    """Random states of the natural size L / T^i: every boundary derivative met to 1e-12 of
    its scale, at both ends."""
    weights = st.floats(-3.0, 3.0)
    initial = [data.draw(weights) * magnitude / duration**i for i in range(1, n)]
    final = [data.draw(weights) * magnitude / duration**i for i in range(1, n)]
    reach = rp.minimum_effort(0.0, magnitude, duration, order=n, initial=initial, final=final,
                              start_time=start_time)
    t = reach.start_time + duration * np.linspace(0.0, 1.0, 201)
    for nu, (v0, v1) in enumerate(zip([0.0] + initial, [magnitude] + final)):
        # M_nu from a dense sample (the exact maximum can only be larger).
        scale = max(np.max(np.abs(reach(t, nu))), abs(v0), abs(v1))
        assert abs(reach(reach.start_time, nu) - v0) <= 1e-12 * scale
        assert abs(reach(reach.end_time, nu) - v1) <= 1e-12 * scale


# Two floats at rest take the binding's shortest conversion (the core's rest-to-rest entry of
# slices); any other spelling of the same numbers takes the request. Both must give the same
# movement, the same parameters and the same errors.
_any_float = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                       st.floats(-10.0, 10.0), st.sampled_from([0.0, -0.0, 1e308, 5e-324]))


@settings(derandomize=True, deadline=None, max_examples=200)
@given(start=_any_float, end=_any_float, duration=_any_float, start_time=_any_float,
       order=st.one_of(st.integers(0, 102), st.floats(0.5, 101.0)))
def test_floats_at_rest_plan_as_any_other_spelling(start, end, duration, start_time, order):
    def plan(a, b):
        try:
            return rp.minimum_effort(a, b, duration, order=order, start_time=start_time)
        except rp.exceptions.ReachplanError as error:
            return type(error), str(error), error.argument
    fast = plan(start, end)
    general = plan(np.float64(start), np.float64(end))  # a float subclass: not the shortcut
    if isinstance(fast, tuple):
        assert fast == general
        return
    assert not isinstance(general, tuple)
    assert fast == general and fast.parameters == general.parameters
    times = np.array([fast.start_time, fast.start_time + 0.3 * fast.duration, fast.end_time, np.nan])
    for nu in (0, 1):
        np.testing.assert_array_equal(fast(times, nu), general(times, nu))

    def cost(trajectory):
        try:
            return trajectory.cost()
        except rp.exceptions.ReachplanError as error:
            return type(error), str(error)
    a, b = cost(fast), cost(general)
    assert a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))
