"""Via points: against independent references and by round trips.

References (recipes here, computed at test time):
- scipy ``make_interp_spline`` with k = 2n - 1 and the derivatives 1..n-1 clamped to 0 at both
  ends: the interpolating spline of odd degree with its knots at the passage times is C^(2n-2)
  and piecewise of degree 2n - 1, i.e. exactly the rest-to-rest via-point optimum;
- the effort of that spline by Gauss-Legendre quadrature on each segment (exact for its
  piecewise polynomial integrand);
- sympy: the exact rational solution of the optimality conditions for n = 2, one via point;
- scipy.optimize on the scipy-spline effort for the optimal passage times.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from scipy.interpolate import make_interp_spline
from scipy.optimize import minimize

import reachplan as rp
from reachplan.exceptions import ArgumentTypeError, IllConditionedError, IllPosedProblemError, InvalidArgumentError


def scipy_via_spline(start, end, duration, order, via, via_times, start_time=0.0):
    """The rest-to-rest optimum through the via points, by scipy."""
    times = np.concatenate([[start_time], via_times, [start_time + duration]])
    points = np.vstack([np.atleast_1d(start), np.atleast_2d(np.asarray(via, float).T).T.reshape(len(via_times), -1), np.atleast_1d(end)])
    k = 2 * order - 1
    clamped = [(i, np.zeros(points.shape[1])) for i in range(1, order)]
    bc = (clamped, clamped) if order > 1 else None
    return make_interp_spline(times, points, k=k, bc_type=bc)


def spline_effort(spline, order, boundaries):
    """1/2 int (x^(n))^2 dt summed over axes, by Gauss-Legendre on each segment."""
    nodes, weights = np.polynomial.legendre.leggauss(order + 1)
    derivative = spline.derivative(order) if order > 0 else spline
    total = 0.0
    for a, b in zip(boundaries[:-1], boundaries[1:]):
        t = 0.5 * (b - a) * nodes + 0.5 * (a + b)
        values = derivative(t).reshape(len(t), -1)
        total += 0.5 * 0.5 * (b - a) * np.sum(weights[:, None] * values**2)
    return total


@pytest.mark.parametrize("order", [1, 2, 3, 4, 5, 6])
@pytest.mark.parametrize("count", [1, 5, 50])
@pytest.mark.parametrize("dims", [1, 3])
def test_rest_to_rest_via_points_match_scipy(order, count, dims):
    rng = np.random.default_rng(1000 * order + 10 * count + dims)
    duration, start_time = 1.7, -0.4
    start = rng.normal(size=dims)
    end = start + rng.normal(size=dims)
    via = rng.normal(size=(count, dims)) * 0.3 + np.linspace(start, end, count + 2)[1:-1]
    # Passage times: a uniform grid jittered by up to a quarter of its spacing.
    spacing = 1.0 / (count + 1)
    fractions = spacing * (np.arange(1, count + 1) + rng.uniform(-0.25, 0.25, size=count))
    via_times = start_time + duration * fractions
    if dims == 1:
        traj = rp.minimum_effort(float(start[0]), float(end[0]), duration, order=order, via=list(via[:, 0]),
                                 via_times=list(via_times), start_time=start_time)
    else:
        traj = rp.minimum_effort(start, end, duration, order=order, via=via, via_times=via_times, start_time=start_time)
    reference = scipy_via_spline(start, end, duration, order, via, via_times, start_time)
    t = np.linspace(start_time, start_time + duration, 1001)
    distance = float(np.linalg.norm(end - start))
    # Tolerance: the contract of docs/accuracy.md (4^n 1e-15 N!/(N-nu)! of the scale), with
    # scipy's own rounding (its collocation solve) at order >= 5 and at 50 points.
    for nu in range(0, min(order, 3) + 1):
        ours = np.asarray(traj(t, nu)).reshape(len(t), dims)
        theirs = reference(t, nu).reshape(len(t), dims)
        scale = max(distance, np.max(np.abs(theirs)))
        tolerance = 1e-12 if order <= 4 else 1e-9
        assert np.max(np.abs(ours - theirs)) <= tolerance * scale, (order, count, dims, nu)
    effort = spline_effort(reference, order, traj.segment_boundaries)
    assert traj.cost() == pytest.approx(effort, rel=1e-11 if order <= 4 else 1e-8)
    np.testing.assert_allclose(np.asarray(traj(traj.via_times)).reshape(count, dims), via, rtol=0, atol=1e-13 * max(1, np.max(np.abs(via))))


def test_order_three_fifty_points_meet_scipy_within_1e_12_of_the_distance():
    rng = np.random.default_rng(3)
    start, end = np.zeros(3), np.array([0.3, -0.2, 0.1])
    via = np.linspace(start, end, 52)[1:-1] + 0.02 * rng.normal(size=(50, 3))
    via_times = np.linspace(0.0, 0.8, 52)[1:-1]
    traj = rp.minimum_effort(start, end, 0.8, order=3, via=via, via_times=via_times)
    reference = scipy_via_spline(start, end, 0.8, 3, via, via_times)
    t = np.linspace(0.0, 0.8, 4001)
    assert np.max(np.abs(traj(t) - reference(t))) <= 1e-12 * np.linalg.norm(end - start)


def test_minimum_acceleration_with_one_via_point_is_the_exact_rational_solution():
    # Recipe (sympy): two cubics on [0, 1/4] and [1/4, 1], x(0) = 0, x'(0) = 0, x(1/4) = 3/4
    # from both sides, x' and x'' continuous, x(1) = 1, x'(1) = 0: eight linear equations.
    s = sympy.symbols("s")
    a = sympy.symbols("a0:4")
    b = sympy.symbols("b0:4")
    left = sum(a[i] * s**i for i in range(4))
    right = sum(b[i] * s**i for i in range(4))
    tau, p = sympy.Rational(1, 4), sympy.Rational(3, 4)
    equations = [left.subs(s, 0), sympy.diff(left, s).subs(s, 0), left.subs(s, tau) - p, right.subs(s, tau) - p,
                 (sympy.diff(left, s) - sympy.diff(right, s)).subs(s, tau),
                 (sympy.diff(left, s, 2) - sympy.diff(right, s, 2)).subs(s, tau),
                 right.subs(s, 1) - 1, sympy.diff(right, s).subs(s, 1)]
    solution = sympy.solve(equations, a + b)
    left, right = left.subs(solution), right.subs(solution)
    cost = sympy.Rational(1, 2) * (sympy.integrate(sympy.diff(left, s, 2) ** 2, (s, 0, tau))
                                   + sympy.integrate(sympy.diff(right, s, 2) ** 2, (s, tau, 1)))
    traj = rp.minimum_effort(0.0, 1.0, 1.0, order=2, via=[0.75], via_times=[0.25])
    for value in [sympy.Rational(k, 16) for k in range(17)]:
        piece = left if value < tau else right
        for nu in range(3):
            exact = float(sympy.diff(piece, s, nu).subs(s, value))
            assert traj(float(value), nu) == pytest.approx(exact, abs=1e-14 * max(1.0, abs(exact)))
    assert traj.cost() == pytest.approx(float(cost), rel=1e-14)


def test_a_via_point_on_the_rest_to_rest_optimum_changes_nothing():
    for order in (3, 8, 12):
        straight = rp.minimum_effort(0.0, 0.3, 0.5, order=order)
        traj = rp.minimum_effort(0.0, 0.3, 0.5, order=order, via=[straight(0.2)], via_times=[0.2])
        t = np.linspace(0.0, 0.5, 301)
        assert np.max(np.abs(traj(t) - straight(t))) <= 4.0**order * 1e-15 * 0.3
        # Its optimal passage time is where the straight movement passes (the cost there is the
        # unconstrained minimum).
        optimal = rp.minimum_effort(0.0, 0.3, 0.5, order=3, via=[straight(0.2)]) if order == 3 else None
        if optimal is not None:
            assert optimal.via_times[0] == pytest.approx(0.2, abs=1e-7)
            assert optimal.cost() == pytest.approx(straight.cost(), rel=1e-12)


def scipy_optimal_times(start, end, duration, order, via):
    """The passage times minimising the scipy-spline effort (Nelder-Mead then BFGS)."""
    count = len(via)

    def effort(theta):
        widths = np.exp(theta - np.max(theta))
        widths /= widths.sum()
        times = duration * np.cumsum(widths)[:-1]
        spline = scipy_via_spline(start, end, duration, order, via, times)
        return spline_effort(spline, order, np.concatenate([[0.0], times, [duration]]))

    result = minimize(effort, np.zeros(count + 1), method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-14, "maxiter": 20000})
    result = minimize(effort, result.x, method="BFGS", options={"gtol": 1e-12})
    widths = np.exp(result.x - np.max(result.x))
    widths /= widths.sum()
    return duration * np.cumsum(widths)[:-1], result.fun


@pytest.mark.parametrize("dims, via", [(1, [[0.9], [0.2]]), (2, [[0.5, 0.4], [0.8, -0.1]]), (3, [[0.2, 0.3, 0.1]])])
def test_optimal_passage_times_match_an_independent_minimisation(dims, via):
    start, end = np.zeros(dims), np.ones(dims)
    via = np.asarray(via, float)
    traj = rp.minimum_effort(start, end, 1.2, order=3, via=via)
    times, cost = scipy_optimal_times(start, end, 1.2, 3, via)
    assert traj.optimal_via_times
    # docs/via-points.md: passage times to 1e-6 of the duration, the criterion to 1e-10.
    np.testing.assert_allclose(traj.via_times, times, atol=1e-6 * 1.2)
    assert traj.cost() == pytest.approx(cost, rel=1e-10)
    assert traj.cost() <= cost * (1 + 1e-12)


def test_optimal_passage_time_of_minimum_jerk_through_a_symmetric_point():
    # By symmetry the passage through the midpoint of a detour lies at T/2.
    traj = rp.minimum_effort([0.0, 0.0], [1.0, 0.0], 1.0, order=3, via=[[0.5, 0.3]])
    assert traj.via_times[0] == pytest.approx(0.5, abs=1e-9)


def test_natural_and_weighted_ends_meet_the_corrected_conditions():
    n, duration = 3, 0.8
    traj = rp.minimum_effort(0.0, 0.3, duration, order=n, via=[0.5, 0.1], via_times=[0.3, 0.5],
                             final=[rp.natural, rp.weighted(0.0, 2.0)])
    end = duration
    # (-1)^(n-1-i) x^(2n-1-i)(T) + w_i (x^(i)(T) - target_i) = 0 (docs/boundary-conditions.md)
    assert abs(traj(end - 1e-12, 4)) <= 1e-9 * np.max(np.abs(traj(np.linspace(0, end, 201), 4)))
    residual = traj(end - 1e-12, 3) + 2.0 * traj(end - 1e-12, 2)
    assert abs(residual) <= 1e-8 * np.max(np.abs(traj(np.linspace(0, end, 201), 3)))
    assert traj(0.3) == pytest.approx(0.5, abs=1e-14)


@pytest.mark.parametrize("final", [[rp.natural, rp.natural], [rp.weighted(0.1, 5.0), rp.weighted(0.0, normalized_weight=12)],
                                   rp.weighted_state([0.0, 0.0], [[4.0, -1.0], [-1.0, 3.0]], orders=[1, 2])])
def test_no_via_point_is_the_boundary_condition_solver(final):
    # An empty via list goes through the via-point system; the boundary-condition solver is an
    # independent implementation of the same criterion.
    ours = rp.minimum_effort(0.0, 0.3, 0.5, order=3, final=final, via=[], via_times=[])
    theirs = rp.minimum_effort(0.0, 0.3, 0.5, order=3, final=final)
    t = np.linspace(0.0, 0.5, 101)
    for nu in range(4):
        scale = np.max(np.abs(theirs(t, nu)))
        assert np.max(np.abs(ours(t, nu) - theirs(t, nu))) <= 1e-11 * scale
    assert ours.cost() == pytest.approx(theirs.cost(), rel=1e-11)


def test_ill_posed_requests_count_the_via_points():
    with pytest.raises(IllPosedProblemError, match="via point"):
        rp.minimum_effort(rp.natural, 0.3, 0.5, order=3, initial=[rp.natural, rp.natural], final=[rp.natural, rp.natural],
                          via=[0.1], via_times=[0.25])
    # Three positions determine every quadratic: unique.
    rp.minimum_effort(0.0, 0.3, 0.5, order=3, initial=[rp.natural, rp.natural], final=[rp.natural, rp.natural],
                      via=[0.1], via_times=[0.25])


def test_result_is_an_ordinary_trajectory():
    traj = rp.minimum_effort([0.0, 0.0], [0.3, 0.0], 0.6, order=4, via=[[0.15, 0.1]], via_times=[1.3], start_time=1.0)
    assert isinstance(traj, rp.ViaPointTrajectory) and isinstance(traj, rp.Trajectory)
    assert traj.via.shape == (1, 2) and traj.order == 4
    np.testing.assert_array_equal(traj.segment_boundaries, [1.0, 1.3, 1.6])
    frame = traj.to_dataframe(rate=100)
    assert list(frame.columns[:3]) == ["time", "position_x", "position_y"]
    assert traj(0.0).tolist() == [0.0, 0.0] and traj(5.0, 1).tolist() == [0.0, 0.0]
    assert np.all(np.isnan(traj(float("nan"))))
    rebuilt = rp.minimum_effort(**traj.parameters)
    assert rebuilt == traj and hash(rebuilt) == hash(traj)
    other = rp.minimum_effort([0.0, 0.0], [0.3, 0.0], 0.6, order=4, via=[[0.15, 0.2]], via_times=[1.3], start_time=1.0)
    assert other != traj
    import pickle
    assert pickle.loads(pickle.dumps(traj)) == traj
    # Derivatives are consistent: integrating the velocity gives the displacement.
    t = np.linspace(1.0, 1.6, 20001)
    velocity = traj(t, 1)
    integral = np.trapezoid(velocity, t, axis=0) if hasattr(np, "trapezoid") else np.trapz(velocity, t, axis=0)
    np.testing.assert_allclose(integral, traj(1.6) - traj(1.0), atol=1e-9)


BAD = [
    (dict(via=[0.1], via_times=[0.6]), InvalidArgumentError, "via_times[0]", "0.6"),
    (dict(via=[0.1], via_times=[0.0]), InvalidArgumentError, "via_times[0]", "0.0"),
    (dict(via=[0.1, 0.2], via_times=[0.3, 0.2]), InvalidArgumentError, "via_times[1]", "0.2"),
    (dict(via=[0.1, 0.2], via_times=[0.3]), InvalidArgumentError, "via_times", "1 times"),
    (dict(via=[float("nan")], via_times=[0.2]), InvalidArgumentError, "via[0]", "nan"),
    (dict(via=[[0.1, 0.2]], via_times=[0.2]), InvalidArgumentError, "via[0]", "2 values"),
    (dict(via_times=[0.2]), InvalidArgumentError, "via_times", "None when via is None"),
    (dict(via=[0.1], via_times=[0.2], order=2.5), InvalidArgumentError, "order", "2.5"),
    (dict(via=[0.1], via_times=[0.2], order=17), IllConditionedError, "order", "17"),
    (dict(via=[0.1], via_times=[float("inf")]), InvalidArgumentError, "via_times[0]", "inf"),
    (dict(via="abc"), ArgumentTypeError, "via", "str"),
    (dict(via=[0.1], via_times=["x"]), ArgumentTypeError, "via_times[0]", "x"),
]


@pytest.mark.parametrize("arguments, error, name, value", BAD)
def test_bad_via_input_names_the_argument_and_the_value(arguments, error, name, value):
    with pytest.raises(error) as raised:
        rp.minimum_effort(0.0, 0.3, 0.5, **arguments)
    message = str(raised.value)
    assert message.startswith(name) and value in message, message


def test_every_spelling_of_the_positions_plans_the_same_movement():
    """Contiguous arrays (copied whole), strided views and integer arrays (read through a borrow
    or converted), lists of floats and of numpy scalars give the same samples bit for bit;
    masked arrays are refused by name."""
    via = np.array([[0.1, 0.2, 0.0], [0.2, 0.1, 0.05]])
    times = np.array([0.3, 0.6])
    t = np.linspace(-0.1, 1.1, 25)
    reference = rp.minimum_effort(np.zeros(3), np.ones(3), 1.0, via=via, via_times=times)(t)
    wide = np.zeros((2, 6))
    wide[:, ::2] = via
    spread = np.array([0.3, 0.0, 0.6])
    spellings = [
        dict(via=wide[:, ::2], via_times=spread[::2]),
        dict(via=np.asfortranarray(via), via_times=list(times)),
        dict(via=[list(row) for row in via], via_times=[np.float64(x) for x in times]),
        dict(via=[np.asarray(row) for row in via], via_times=tuple(times)),
    ]
    for spelling in spellings:
        np.testing.assert_array_equal(rp.minimum_effort(np.zeros(3), np.ones(3), 1.0, **spelling)(t), reference)
    whole = rp.minimum_effort(0.0, 3.0, 1.0, via=np.array([1, 2]), via_times=[0.3, 0.6])(t)
    np.testing.assert_array_equal(rp.minimum_effort(0.0, 3.0, 1.0, via=[1.0, 2.0], via_times=[0.3, 0.6])(t), whole)
    masked = np.ma.masked_array(via, mask=[[0, 1, 0], [0, 0, 0]])
    with pytest.raises(ArgumentTypeError) as raised:
        rp.minimum_effort(np.zeros(3), np.ones(3), 1.0, via=masked, via_times=times)
    assert raised.value.argument == "via[0]"
    with pytest.raises(ArgumentTypeError) as raised:
        rp.minimum_effort(np.ma.masked_array(np.zeros(3)), np.ones(3), 1.0, via=via, via_times=times)
    assert raised.value.argument == "start"


def test_vector_via_points_of_the_wrong_dimension():
    with pytest.raises(InvalidArgumentError, match=r"via\[1\] must be a number or one value per axis of the movement \(3\)"):
        rp.minimum_effort(np.zeros(3), np.ones(3), 1.0, via=[[0.1, 0.2, 0.3], [0.1, 0.2]], via_times=[0.3, 0.6])


def test_high_orders_and_many_via_points_are_accurate_at_the_via_points():
    rng = np.random.default_rng(12)
    via = rng.normal(size=60)
    times = np.linspace(0.0, 2.0, 62)[1:-1]
    for order in (3, 8, 12):
        traj = rp.minimum_effort(0.0, 1.0, 2.0, order=order, via=via, via_times=times)
        np.testing.assert_allclose(traj(times), via, atol=1e-12)
        assert traj.condition < 1e12
        assert math.isfinite(traj.cost())
