"""The minimum-time model (paper Section IV) against independent references.

Reference recipe (``bang_bang_nodes``): the switchings tau_i = sin^2(pi i / 2n) in mpmath at
50 digits and an exact forward integration of the chain x^(n) = (-1)^i Ubar from rest,
interval by interval (Taylor steps are exact for polynomials), Ubar = 2^(2(n-1)) (n-1)!. It
shares no code with reachplan (which uses double-double arithmetic, truncated-power sums and
a mirrored second half).
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import reachplan
from reachplan import InvalidArgumentError, IllConditionedError, MinimumTimeTrajectory, minimum_time
from reachplan.exceptions import ArgumentTypeError
from reachplan.minimum_time import MAX_ORDER, switch_fractions

from _minimum_time_reference import (DPS, bang_bang_nodes, bang_bang_value,
                                    closed_form_midpoint_velocity)


# ----------------------------------------------------------------------------- Table I
@pytest.mark.parametrize("n", range(1, 13))
def test_table_one_minimum_time_column(n):
    length, bound = 0.3, 7.5
    reach = minimum_time(0.2, 0.2 + length, order=n, max_control=bound)
    measured = reach(reach.start_time + reach.duration / 2, 1) * reach.duration / length
    simulated = bang_bang_value(bang_bang_nodes(n), mp.mpf(1) / 2, 1)
    closed = closed_form_midpoint_velocity(n)
    assert abs(simulated - closed) < mp.mpf(10) ** -40
    assert abs(measured - float(simulated)) <= 1e-12 * float(simulated)


def test_table_one_printed_digits():
    printed = [1.0, 2.0, 2.0, 2.343, 2.584, 2.823, 3.039, 3.242]
    for n, value in enumerate(printed, start=1):
        reach = minimum_time(0.0, 1.0, order=n, duration=1.0)
        assert round(reach(0.5, 1), 3) == value


def test_minimum_time_jerk_peak_lies_between_minimum_jerk_and_snap():
    # Comment 2 of Sec. IV: 15/8 (minimum jerk) < 2 (minimum time, n = 3) < 2.1875 (snap).
    peak = minimum_time(0.0, 1.0, order=3, duration=1.0).peak_speed
    assert 15 / 8 < peak < 35 / 16
    assert abs(peak - 2.0) < 1e-14


# ------------------------------------------------------------------- every derivative
@pytest.mark.parametrize("n", [1, 2, 3, 4, 7, 12, 20, MAX_ORDER])
def test_every_derivative_matches_the_high_precision_simulation(n):
    nodes = bang_bang_nodes(n)
    reach = minimum_time(0.0, 1.0, order=n, duration=1.0)
    rng = np.random.default_rng(n)
    tau = [float(t) for t in nodes[0]]
    s = np.concatenate([rng.random(25), [0.0, 0.5, 1.0], np.array(tau) + 1e-9,
                        np.array(tau[1:]) - 1e-9])
    s = np.clip(s, 0.0, 1.0)
    grid = np.linspace(0.0, 1.0, 81)
    for k in range(n + 2):
        values = reach(s, k)
        reference = np.array([float(bang_bang_value(nodes, x, k)) for x in s])
        scale = max(np.max(np.abs(reference)),
                    max(abs(float(bang_bang_value(nodes, x, k))) for x in grid), 1e-300)
        if k > n:
            assert np.all(values == 0.0)
            continue
        if k == n:  # the control: one-sided values at the switchings (documented convention)
            away = np.min(np.abs(s[:, None] - np.array(tau)[None, 1:-1]), axis=1) > 1e-12 \
                if n > 1 else np.ones(s.size, bool)
            values, reference = values[away], reference[away]
        error = np.max(np.abs(values - reference)) / scale
        assert error <= 1e-13, f"n={n} k={k}: {error:.2e}"


def test_nan_time_gives_nan_and_outside_holds_the_boundary_state():
    reach = minimum_time(1.0, -1.0, order=4, max_control=3.0)
    assert math.isnan(reach(float("nan"), 2))
    assert reach(-5.0) == 1.0 and reach(reach.end_time + 1.0) == -1.0
    assert reach(-5.0, 1) == 0.0 and reach(reach.end_time + 1.0, 4) == 0.0


# ------------------------------------------------------------- random distances, bounds
@settings(derandomize=True, deadline=None, max_examples=60)
@given(order=st.integers(1, 20),
       start=st.floats(-10.0, 10.0),
       length=st.floats(1e-3, 1e3).flatmap(lambda x: st.sampled_from([x, -x])),
       bound=st.floats(1e-2, 1e4),
       start_time=st.floats(-5.0, 5.0))
def test_random_movements_reach_the_end_state_with_the_bound_on_every_interval(
        order, start, length, bound, start_time):
    n = order
    end = start + length
    length = end - start
    reach = minimum_time(start, end, order=n, max_control=bound, start_time=start_time)
    with mp.workdps(DPS):
        duration = (mp.mpf(4) ** (n - 1) * mp.factorial(n - 1) * abs(mp.mpf(length))
                    / mp.mpf(bound)) ** (mp.mpf(1) / n)                                 # eq. 42
        switches = [mp.mpf(start_time) + duration * mp.sin(mp.pi * i / (2 * n)) ** 2
                    for i in range(n + 1)]                                              # eq. 43
    T = reach.duration
    assert abs(T - float(duration)) <= 1e-13 * float(duration)
    assert reach.cost() == T
    assert np.all(np.abs(reach.switch_times - np.array([float(t) for t in switches]))
                  <= 1e-13 * (float(duration) + abs(start_time)))
    t_end = reach.end_time
    # Time itself is rounded: t_end maps to s = 1 - O(eps |t_end| / T) (speed <= 6 L / T).
    time_rounding = 6 * abs(length) / T * 4e-16 * abs(t_end)
    assert abs(reach(t_end) - end) <= 1e-12 * abs(length) + 1e-15 * abs(end) + time_rounding
    grid = np.linspace(reach.start_time, t_end, 201)
    for k in range(1, n):
        # Relative to the derivative's largest magnitude (t_end maps to s = 1 - ulp at worst).
        scale = np.max(np.abs(reach(grid, k)))
        assert abs(reach(t_end, k)) <= 1e-12 * scale
        assert abs(reach(reach.start_time, k)) <= 1e-12 * scale
    midpoints = 0.5 * (reach.switch_times[1:] + reach.switch_times[:-1])
    control = reach(midpoints, n)
    assert np.all(np.abs(np.abs(control) - bound) <= 1e-12 * bound)
    assert np.array_equal(np.sign(control), reach.control_signs)
    assert np.all(reach(midpoints, n + 1) == 0.0)
    assert reach.max_control == bound and reach.control_magnitude == bound


@settings(derandomize=True, deadline=None, max_examples=30)
@given(order=st.integers(1, 12), duration=st.floats(0.05, 20.0), length=st.floats(1e-3, 10.0))
def test_duration_gives_the_smallest_bound(order, duration, length):
    reach = minimum_time(0.0, length, order=order, duration=duration)
    assert reach.duration == duration
    again = minimum_time(0.0, length, order=order, max_control=reach.max_control)
    assert abs(again.duration - duration) <= 1e-14 * duration
    with mp.workdps(DPS):
        expected = (mp.mpf(4) ** (order - 1) * mp.factorial(order - 1) * mp.mpf(length)
                    / mp.mpf(duration) ** order)
    assert abs(reach.max_control - float(expected)) <= 1e-13 * float(expected)


def test_multi_axis_straight_line_synchronised_to_the_slowest_axis():
    start, end, bounds = np.array([0.0, 1.0, 2.0]), np.array([0.5, -1.0, 2.0]), [2.0, 3.0, 1.0]
    reach = minimum_time(start, end, order=3, max_control=bounds)
    per_axis = [(16 * 2 * abs(L) / U) ** (1 / 3) if L else 0.0
                for L, U in zip(end - start, bounds)]
    assert abs(reach.duration - max(per_axis)) <= 1e-14 * max(per_axis)
    t = np.linspace(reach.start_time, reach.end_time, 101)
    position = reach(t)
    direction = (end - start) / np.linalg.norm(end - start)
    offsets = position - start
    assert np.allclose(offsets - np.outer(offsets @ direction, direction), 0.0, atol=1e-15)
    assert np.allclose(reach(reach.end_time), end, rtol=0, atol=1e-15)
    mid = 0.5 * (reach.switch_times[:-1] + reach.switch_times[1:])
    control = np.abs(reach(mid, 3))
    limiting = int(np.argmax(per_axis))
    assert np.allclose(control[:, limiting], bounds[limiting], rtol=1e-14, atol=0)
    assert np.all(control <= np.array(bounds) * (1 + 1e-14))
    assert np.all(control[:, 2] == 0.0)
    assert reach.control_signs.shape == (3, 3)
    assert np.array_equal(reach.control_signs[:, 2], [0.0, 0.0, 0.0])
    assert np.array_equal(reach.control_signs[:, 1], [-1.0, 1.0, -1.0])
    assert np.allclose(reach.control_magnitude, control[0], rtol=1e-14)
    assert np.array_equal(reach.max_control, bounds)


def test_switch_fractions_helper_is_correctly_rounded():
    for n in (2, 5, 17, 30):
        with mp.workdps(DPS):
            reference = [float(mp.sin(mp.pi * i / (2 * n)) ** 2) for i in range(n + 1)]
        assert switch_fractions(n).tolist() == reference


# ------------------------------------------------------------------------------ Ruckig
ruckig = pytest.importorskip("ruckig")


def _ruckig(order: int, length: float, bound: float):
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [length]
    limits = [math.inf, math.inf, math.inf]
    limits[order - 1] = bound
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [limits[0]], [limits[1]], [limits[2]]
    trajectory = ruckig.Trajectory(1)
    result = ruckig.Ruckig(1).calculate(inp, trajectory)
    assert result in (ruckig.Result.Working, ruckig.Result.Finished)
    return trajectory


@settings(derandomize=True, deadline=None, max_examples=40)
@given(order=st.integers(1, 3), length=st.floats(0.01, 5.0), bound=st.floats(0.1, 50.0))
def test_agrees_with_ruckig_for_orders_up_to_three(order, length, bound):
    peer = _ruckig(order, length, bound)
    reach = minimum_time(0.0, length, order=order, max_control=bound)
    assert abs(reach.duration - peer.duration) <= 1e-12 * peer.duration
    # Ruckig's phase boundaries (zero-length phases dropped) are the interior switchings.
    phases = np.cumsum(peer.profiles[0][0].t)
    boundaries = np.unique(np.round(phases[(phases > 1e-12 * peer.duration)
                                           & (phases < peer.duration * (1 - 1e-12))], 14))
    assert np.allclose(boundaries, reach.switch_times[1:-1], rtol=0, atol=1e-12 * peer.duration)
    t = np.linspace(0.0, reach.duration, 97)
    samples = np.array([[v[0] for v in peer.at_time(x)] for x in t])
    for k in range(3):
        ours = reach(t, k)
        scale = max(np.max(np.abs(samples[:, k])), np.max(np.abs(ours)), 1e-300)
        if k > order:  # ruckig reports 0 above the bounded derivative
            continue
        if k == order:  # the control: compare away from the switchings
            inside = np.min(np.abs(t[:, None] - reach.switch_times[None, :]), axis=1) > 1e-9
            assert np.allclose(ours[inside], samples[inside, k], rtol=0, atol=1e-9 * scale)
            continue
        assert np.max(np.abs(ours - samples[:, k])) <= 1e-9 * scale


# ---------------------------------------------------------------------- object behaviour
def test_parameters_rebuild_the_trajectory_and_attributes_are_read_only():
    reach = minimum_time([0.0, 1.0], [0.3, 0.2], order=5, max_control=4.0, start_time=0.25)
    assert isinstance(reach, MinimumTimeTrajectory) and isinstance(reach, reachplan.Trajectory)
    assert reach.model == "minimum_time"
    again = getattr(reachplan, reach.model)(**reach.parameters)
    assert again.duration == reach.duration and again.start_time == 0.25
    assert set(reach.parameters) == {"start", "end", "order", "max_control", "duration",
                                     "start_time"}
    with pytest.raises(AttributeError):
        reach.duration = 1.0
    with pytest.raises(AttributeError):
        reach.foo = 1.0
    with pytest.raises(TypeError):
        reach.parameters["order"] = 4
    with pytest.raises(ValueError):
        reach.switch_times[0] = 1.0
    with pytest.raises(TypeError):
        MinimumTimeTrajectory(None)
    assert "minimum_time" in repr(reach) and reach.criterion.startswith("T")
    assert reach.order == 5 and reach.switch_times.shape == (6,)


def test_derivatives_are_consistent():
    reach = minimum_time(0.0, 2.0, order=6, max_control=1.0)
    t = np.linspace(0.1, reach.duration - 0.1, 37)
    step = 1e-5
    # Away from the switchings, where x^(n-1) has kinks.
    t = t[np.min(np.abs(t[:, None] - reach.switch_times[None, :]), axis=1) > 1e-3]
    for k in range(5):
        numeric = (reach(t + step, k) - reach(t - step, k)) / (2 * step)
        assert np.allclose(numeric, reach(t, k + 1), rtol=1e-6,
                           atol=1e-6 * np.max(np.abs(reach(t, k + 1))))


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, argument, texts", [
    ({"max_control": 0.0}, "max_control", ("got 0",)),
    ({"max_control": -1.0}, "max_control", ("got -1",)),
    ({"max_control": math.inf}, "max_control", ("got inf",)),
    ({"max_control": math.nan}, "max_control", ("got nan", "got NaN")),
    ({"max_control": np.float64(-1.5)}, "max_control", ("got -1.5",)),
    ({"duration": 0.0}, "duration", ("got 0.0",)),
    ({"duration": -2.0}, "duration", ("got -2.0",)),
    ({"duration": math.nan}, "duration", ("got nan",)),
    ({"duration": math.inf}, "duration", ("got inf",)),
    ({"max_control": 1.0, "duration": 1.0}, "max_control", ("got both",)),
    ({}, "max_control", ("got neither",)),
    ({"max_control": 1.0, "order": 0}, "order", ("got 0",)),
    ({"max_control": 1.0, "order": -3}, "order", ("got -3",)),
    ({"max_control": 1.0, "order": 2.5}, "order", ("got 2.5",)),
])
def test_bad_input_is_a_clear_error(kwargs, argument, texts):
    with pytest.raises(InvalidArgumentError) as caught:
        minimum_time(0.0, 1.0, **kwargs)
    assert caught.value.argument == argument
    message = str(caught.value)
    assert message.startswith(argument) and any(text in message for text in texts), message


def test_vector_bound_must_be_positive_per_axis():
    with pytest.raises(InvalidArgumentError, match="max_control must be positive") as caught:
        minimum_time([0.0, 0.0], [1.0, 1.0], max_control=[1.0, -2.0])
    assert "-2" in str(caught.value)


def test_more_bad_input():
    with pytest.raises(InvalidArgumentError, match="zero-length") as caught:
        minimum_time(0.5, 0.5, max_control=1.0)
    assert caught.value.argument == "end"
    with pytest.raises(InvalidArgumentError, match="zero-length"):
        minimum_time([0.5, 1.0], [0.5, 1.0], duration=1.0)
    with pytest.raises(IllConditionedError) as caught:
        minimum_time(0.0, 1.0, order=MAX_ORDER + 1, max_control=1.0)
    assert caught.value.argument == "order" and str(MAX_ORDER) in str(caught.value)
    for huge in (10 ** 30, np.int64(2 ** 62)):
        with pytest.raises(IllConditionedError):
            minimum_time(0.0, 1.0, order=huge, max_control=1.0)
    with pytest.raises(IllConditionedError):
        switch_fractions(10 ** 30)
    with pytest.raises(ArgumentTypeError):
        minimum_time(0.0, 1.0, order="3", max_control=1.0)
    with pytest.raises(ArgumentTypeError):
        minimum_time(0.0, 1.0, order=True, max_control=1.0)
    with pytest.raises(InvalidArgumentError, match="start must be finite"):
        minimum_time(math.nan, 1.0, max_control=1.0)
    with pytest.raises(InvalidArgumentError, match="one value per axis"):
        minimum_time([0.0, 0.0], [1.0, 1.0], max_control=[1.0, 2.0, 3.0])
    with pytest.raises(InvalidArgumentError, match="start_time"):
        minimum_time(0.0, 1.0, max_control=1.0, start_time=math.inf)
    assert minimum_time(0.0, 1.0, order=3.0, max_control=2.0).order == 3


@pytest.mark.parametrize("n", [1, 3, 8, 20])
def test_array_kernel_agrees_with_point_evaluation(n):
    # Sorted arrays take the lane-parallel path, single floats the scalar path.
    reach = minimum_time(0.0, 1.0, order=n, duration=2.0, start_time=1.0)
    t = np.linspace(0.5, 3.5, 2003)
    for k in range(n + 2):
        values = reach(t, k)
        points = np.array([reach(float(x), k) for x in t])
        assert np.array_equal(values, points), (n, k)
        shuffled = np.random.default_rng(k).permutation(t.size)
        assert np.array_equal(reach(t[shuffled], k), values[shuffled])
