"""Bounded-control minimum effort (Sec. IV, comment 3) against independent references.

- At T = T_min: the bang-bang movement, and its effort against a 50-digit mpmath quadrature
  of the independent simulation in _minimum_time_reference.
- n = 3, m = 2 (minimum acceleration, bounded jerk), T = 1.2 T_min: the semi-analytic
  solution. With the symmetric structure jerk +U on [0, t1], -c on [t1, T - t1], +U on
  [T - t1, T], the acceleration is a(t) = U t, U t1 - c (t - t1), -U (T - t); antisymmetry
  about T/2 gives U t1 = c (T/2 - t1) and the end position gives int_0^T (T - t) a dt = L.
  These two equations are solved with mpmath.findroot, and the cost 1/2 int a^2 dt by
  quadrature. Discretisation tolerance (measured): cost to 6e-9 relative at 1000 intervals.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import reachplan
from reachplan import InfeasibleError, InvalidArgumentError, bounded_effort, minimum_time
from reachplan.exceptions import ArgumentTypeError, IllConditionedError, TooLargeError

from _minimum_time_reference import DPS, bang_bang_effort


def _minimum_duration(n, length, bound):
    with mp.workdps(DPS):
        return float((mp.mpf(4) ** (n - 1) * mp.factorial(n - 1) * abs(mp.mpf(length))
                      / mp.mpf(bound)) ** (mp.mpf(1) / n))


@pytest.mark.parametrize("n, m", [(2, 1), (3, 2), (4, 3), (5, 4)])
def test_at_the_minimum_time_it_is_the_bang_bang_movement(n, m):
    length, bound = 0.4, 3.0
    t_min = _minimum_duration(n, length, bound)
    plan = bounded_effort(0.1, 0.1 + length, t_min, order=n, cost_order=m, max_control=bound)
    reference = minimum_time(0.1, 0.1 + length, order=n, max_control=bound)
    assert abs(reference.duration - t_min) <= 1e-14 * t_min
    t = np.linspace(0.0, t_min, 301)
    # Away from the switchings (where x^(n) takes one-sided values).
    t = t[np.min(np.abs(t[:, None] - reference.switch_times[None, 1:-1]), axis=1) > 1e-9]
    for k in range(n + 1):
        expected = reference(t * reference.duration / t_min, k)
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(plan(t, k) - expected)) <= 1e-13 * scale
    expected = 0.5 * length ** 2 * t_min ** (1 - 2 * m) * float(bang_bang_effort(n, m))
    assert abs(plan.cost() - expected) <= 1e-12 * expected
    # One ulp below T_min is still T_min (to rounding), not infeasible.
    slightly_below = bounded_effort(0.1, 0.1 + length, t_min * (1 - 1e-13), order=n,
                                    cost_order=m, max_control=bound)
    assert np.allclose(slightly_below(t, 1), plan(t, 1), rtol=1e-11, atol=1e-12)


def test_below_the_minimum_time_is_infeasible_and_says_so():
    t_min = _minimum_duration(3, 1.0, 2.0)
    with pytest.raises(InfeasibleError) as caught:
        bounded_effort(0.0, 1.0, 0.99 * t_min, order=3, max_control=2.0)
    assert caught.value.argument == "duration"
    assert f"{t_min:.12g}"[:10] in str(caught.value) and "T_min" in str(caught.value)


def _semi_analytic(length, bound, duration):
    U, L, T = mp.mpf(bound), mp.mpf(length), mp.mpf(duration)
    with mp.workdps(DPS):
        def acceleration(t, t1, c):
            if t < t1:
                return U * t
            if t > T - t1:
                return -U * (T - t)
            return U * t1 - c * (t - t1)

        def equations(t1, c):
            end = mp.quad(lambda t: (T - t) * acceleration(t, t1, c), [0, t1, T - t1, T])
            return [U * t1 - c * (T / 2 - t1), end - L]

        t1, c = mp.findroot(equations, (T / 5, U / 3))
        cost = mp.quad(lambda t: acceleration(t, t1, c) ** 2, [0, t1, T - t1, T]) / 2
        return float(t1), float(c), float(cost)


@pytest.mark.parametrize("length, bound", [(1.0, 1.0), (0.3, 12.0)])
def test_minimum_acceleration_with_bounded_jerk_matches_the_semi_analytic_solution(length, bound):
    t_min = _minimum_duration(3, length, bound)
    duration = 1.2 * t_min
    plan = bounded_effort(0.0, length, duration, order=3, cost_order=2, max_control=bound)
    t1, c, cost = _semi_analytic(length, bound, duration)
    assert abs(plan.cost() - cost) <= 1e-12 * cost
    # The exact control: +U, then -c, then +U, switching at t1 and T - t1 (to 1e-9 T).
    t = np.linspace(0.0, duration, 40001)
    jerk = plan(t, 3)
    assert np.all(np.abs(jerk) <= bound * (1 + 1e-12))
    gap = 1e-9 * duration
    assert np.allclose(jerk[(t < t1 - gap) | (t > duration - t1 + gap)], bound, rtol=1e-14, atol=0)
    singular = (t > t1 + gap) & (t < duration - t1 - gap)
    assert np.max(np.abs(jerk[singular] + c)) <= 1e-9 * bound
    # The end state, to rounding.
    assert abs(plan(duration) - length) <= 1e-12 * length
    for k in (1, 2):
        assert abs(plan(duration, k)) <= 1e-12 * np.max(np.abs(plan(t, k)))
    # Not bang-bang: the conjecture of comment 3 fails above T_min.
    assert np.mean(np.abs(jerk) < 0.5 * bound) > 0.5


def _assert_within_the_bound_and_at_rest_at_the_end(plan, order, end, bound, samples):
    """|x^(n)| <= U on `samples` times, x(T) = end and the derivatives 1..n-1 zero at T (to
    1e-12 of the distance and 1e-11 of each derivative's largest sampled value)."""
    T = plan.duration
    t = np.linspace(0.0, T, samples)
    assert np.all(np.abs(plan(t, order)) <= bound * (1 + 1e-12))
    length = end - plan.start
    assert abs(plan(T) - end) <= 1e-12 * abs(length) + 1e-15
    for k in range(1, order):
        assert abs(plan(T, k)) <= 1e-11 * np.max(np.abs(plan(t, k)))


@settings(derandomize=True, deadline=None, max_examples=12)
@given(order=st.integers(2, 5), ratio=st.floats(1.25, 3.0), length=st.floats(-2.0, 2.0),
       bound=st.floats(0.5, 50.0), data=st.data())
def test_random_problems_meet_the_bound_and_the_end_state(order, ratio, length, bound, data):
    if abs(length) < 1e-3:
        length = 1e-3
    cost_order = order - 1
    t_min = _minimum_duration(order, length, bound)
    plan = bounded_effort(1.0, 1.0 + length, ratio * t_min, order=order, cost_order=cost_order,
                          max_control=bound, intervals=300)
    T = plan.duration
    _assert_within_the_bound_and_at_rest_at_the_end(plan, order, 1.0 + length, bound, 1201)
    # The optimum beats the bang-bang movement scaled to T (feasible: the bound is U).
    bang = minimum_time(1.0, 1.0 + length, order=order, duration=T)
    samples = np.linspace(0.0, T, 20001)
    bang_cost = 0.5 * np.trapezoid(bang(samples, cost_order) ** 2, samples)
    assert plan.cost() <= bang_cost * (1 + 1e-6)


def test_multi_axis_plans_each_axis():
    plan = bounded_effort([0.0, 1.0, 2.0], [0.5, 1.0, 1.0], 3.0, order=3, max_control=[1.0, 1.0, 2.0])
    assert plan.dims == 3
    assert np.allclose(plan(3.0), [0.5, 1.0, 1.0], rtol=0, atol=1e-14)
    assert np.all(plan(np.linspace(0, 3, 50))[:, 1] == 1.0)
    single = bounded_effort(0.0, 0.5, 3.0, order=3, max_control=1.0)
    assert abs(plan.cost() - single.cost() - bounded_effort(2.0, 1.0, 3.0, order=3,
                                                            max_control=2.0).cost()) < 1e-12


def test_parameters_rebuild_the_trajectory():
    plan = bounded_effort(0.0, 1.0, 5.0, order=3, cost_order=2, max_control=1.0, intervals=200)
    again = getattr(reachplan, plan.model)(**plan.parameters)
    assert again.cost() == plan.cost()


@pytest.mark.parametrize("kwargs, error, argument", [
    ({"duration": 0.0}, InvalidArgumentError, "duration"),
    ({"duration": math.nan}, InvalidArgumentError, "duration"),
    ({"max_control": 0.0}, InvalidArgumentError, "max_control"),
    ({"max_control": math.inf}, InvalidArgumentError, "max_control"),
    ({"max_control": None}, InvalidArgumentError, "max_control"),
    ({"order": 1}, InvalidArgumentError, "order"),
    ({"order": 2.5}, InvalidArgumentError, "order"),
    ({"order": 3, "cost_order": 3}, InvalidArgumentError, "cost_order"),
    ({"order": 3, "cost_order": 0}, InvalidArgumentError, "cost_order"),
    ({"order": 3, "cost_order": 1}, InvalidArgumentError, "cost_order"),
    ({"intervals": 5}, InvalidArgumentError, "intervals"),
    ({"intervals": 10 ** 12}, TooLargeError, "intervals"),
    ({"intervals": 10 ** 30}, InvalidArgumentError, "intervals"),
    ({"intervals": -5}, InvalidArgumentError, "intervals"),
    ({"order": -1}, InvalidArgumentError, "order"),
    ({"order": "3"}, ArgumentTypeError, "order"),
    ({"cost_order": 1.5}, ArgumentTypeError, "cost_order"),
    ({"max_control": [1.0, 2.0]}, InvalidArgumentError, "max_control"),
    ({"max_control": "fast"}, ArgumentTypeError, "max_control"),
    ({"start_time": math.inf}, InvalidArgumentError, "start_time"),
    ({"intervals": 100.5}, ArgumentTypeError, "intervals"),
    ({"order": 13}, InvalidArgumentError, "order"),
])
def test_bad_input_is_a_clear_error(kwargs, error, argument):
    arguments = {"duration": 10.0, "order": 3, "max_control": 1.0}
    arguments.update(kwargs)
    duration = arguments.pop("duration")
    with pytest.raises(error) as caught:
        bounded_effort(0.0, 1.0, duration, **arguments)
    assert caught.value.argument == argument
    assert str(caught.value).startswith(argument)


@pytest.mark.parametrize("start, end, error, argument", [
    ([0.0, math.nan], [1.0, 1.0], InvalidArgumentError, "start"),
    (0.0, [1.0, math.inf], InvalidArgumentError, "end"),
    (10 ** 400, 0.0, InvalidArgumentError, "start"),
    ([[0.0, 1.0]], [[1.0, 2.0]], InvalidArgumentError, "start"),
    ([0.0, 0.0], [1.0, 1.0, 1.0], InvalidArgumentError, "end"),
    ([], [], InvalidArgumentError, "start"),
    ("a", 1.0, ArgumentTypeError, "start"),
    (0.0, None, ArgumentTypeError, "end"),
    (-1e308, 1e308, InvalidArgumentError, "end"),
])
def test_bad_positions_are_a_clear_error(start, end, error, argument):
    with pytest.raises(error) as caught:
        bounded_effort(start, end, 10.0, max_control=1.0)
    assert caught.value.argument == argument
    assert str(caught.value).startswith(argument)


@settings(derandomize=True, deadline=None, max_examples=10)
@given(order=st.integers(6, 10), ratio=st.floats(1.001, 5.0), length=st.floats(-2.0, 2.0),
       bound=st.floats(0.5, 50.0))
def test_high_orders_meet_the_bound_and_the_end_state_from_near_the_minimum_time(order, ratio, length, bound):
    # Orders 6 to 10 are resolved at every duration of the documented sweep
    # (docs/bounded-effort.md); here random ones, lengths and bounds. Between the sweep's
    # durations Newton's method can stop a little short of the end-state contract (order 10 at
    # 1.0039 T_min: 2.8e-12 of its scale): then the documented loud refusal, never an answer.
    if abs(length) < 1e-3:
        length = 1e-3
    t_min = _minimum_duration(order, length, bound)
    try:
        plan = bounded_effort(1.0, 1.0 + length, ratio * t_min, order=order, max_control=bound)
    except IllConditionedError as error:
        assert "the end state is missed by" in str(error)
        return
    _assert_within_the_bound_and_at_rest_at_the_end(plan, order, 1.0 + length, bound, 2001)
    kinds = list(plan.arc_kinds)
    mirror = {"upper": "lower", "lower": "upper", "singular": "singular"} if order % 2 == 0 else None
    expected = [mirror[k] for k in reversed(kinds)] if mirror else list(reversed(kinds))
    assert kinds == expected


def test_a_scalar_bound_and_a_scalar_position_apply_to_every_axis():
    plan = bounded_effort(0.0, [1.0, -2.0], 10.0, max_control=1.0)
    per_axis = bounded_effort([0.0, 0.0], [1.0, -2.0], 10.0, max_control=[1.0, 1.0])
    t = np.linspace(0.0, 10.0, 101)
    assert np.array_equal(plan(t), per_axis(t))


def test_order_four_just_above_the_minimum_time_has_five_exact_arcs():
    # n = 4 (m = 3) at 1.05 T_min: + - singular + -, the singular control a polynomial of
    # degree n - 3 = 1 strictly inside the bounds (docs/bounded-effort.md), exact: a line.
    bound = 1.0
    duration = 1.05 * _minimum_duration(4, 1.0, bound)
    plan = bounded_effort(0.0, 1.0, duration, order=4, cost_order=3, max_control=bound)
    t = np.linspace(0.0, duration, 20001)[:-1]
    u = plan(t, 4)
    kind = np.where(u >= bound * (1 - 1e-12), "+", np.where(u <= -bound * (1 - 1e-12), "-", "s"))
    change = np.flatnonzero(kind[1:] != kind[:-1]) + 1
    starts = np.concatenate([[0], change])
    assert "".join(kind[starts]) == "+-s+-"
    begin, end = starts[2], starts[3]
    inside = slice(begin + 2, end - 2)
    slope, intercept = np.polyfit(t[inside], u[inside], 1)
    assert np.max(np.abs(u[inside] - (slope * t[inside] + intercept))) <= 1e-9 * bound
    assert np.max(np.abs(u[inside])) < bound


def test_order_twelve_near_the_minimum_time_is_a_loud_error():
    # Order 12 at 1.05 T_min: no starting point (the large-duration structure, the
    # discretised QP, the continuation) reaches the optimality conditions, so the core says so
    # instead of answering.
    duration = 1.05 * _minimum_duration(12, 1.0, 1.0)
    with pytest.raises(IllConditionedError, match="arc structure"):
        bounded_effort(0.0, 1.0, duration, order=12, max_control=1.0)


_QP_REFERENCE = json.loads((Path(__file__).parent / "reference" / "bounded_effort_qp.json").read_text())


@pytest.mark.parametrize("case", _QP_REFERENCE["cases"], ids=lambda c: f"n{c['order']}-{c['ratio']}")
def test_cost_is_below_the_fine_grid_qp_of_cvxpy(case):
    # The QP's zero-order-hold controls are feasible, so its optimum bounds the exact one from
    # above, and it converges to it (gap ~ 1/N^2; larger where bang arcs are shorter than a
    # piece): tests/reference/bounded_effort_qp.py.
    n, ratio = case["order"], case["ratio"]
    bound = 4 ** (n - 1) * math.factorial(n - 1) * ratio ** n
    plan = bounded_effort(0.0, 1.0, 1.0, order=n, max_control=bound)
    upper = case["cost_upper_bound"]
    assert plan.cost() <= upper * (1 + 1e-9)
    assert plan.cost() >= upper * (1 - 1e-2)


def test_order_twelve_far_from_the_minimum_time_is_exact():
    duration = 100 * _minimum_duration(12, 1.0, 1.0)
    plan = bounded_effort(0.0, 1.0, duration, order=12, max_control=1.0)
    t = np.linspace(0.0, duration, 2001)
    assert abs(plan(duration) - 1.0) <= 1e-12
    for k in range(1, 12):
        assert abs(plan(duration, k)) <= 1e-11 * np.max(np.abs(plan(t, k)))
    assert np.all(np.abs(plan(t, 12)) <= 1.0 + 1e-12)


def test_switch_times_and_arc_kinds_are_attributes():
    t_min = _minimum_duration(3, 1.0, 1.0)
    plan = bounded_effort(0.5, 1.5, 1.2 * t_min, order=3, max_control=1.0, start_time=2.0)
    assert isinstance(plan, reachplan.BoundedEffortTrajectory) and isinstance(plan, reachplan.Trajectory)
    assert plan.arc_kinds == ("upper", "singular", "upper")
    times = plan.switch_times
    assert times[0] == 2.0 and times[-1] == plan.end_time and not times.flags.writeable
    t1, c, _ = _semi_analytic(1.0, 1.0, 1.2 * t_min)
    assert abs(times[1] - 2.0 - t1) <= 1e-9 * plan.duration
    # The control on each arc: +U, then -c (constant), then +U.
    middle = 0.5 * (times[1:] + times[:-1])
    assert np.allclose(plan(middle, 3), [1.0, -c, 1.0], rtol=1e-9, atol=0)
    both = bounded_effort([0.0, 0.0], [1.0, 0.0], 1.2 * t_min, order=3, max_control=1.0)
    assert both.arc_kinds == (("upper", "singular", "upper"), ("singular",))
    assert len(both.switch_times) == 2 and list(both.switch_times[1]) == [0.0, both.duration]
