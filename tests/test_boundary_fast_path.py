"""The compiled fast path of minimum_effort / minimum_jerk with natural and weighted boundary
conditions (1-D, plain numbers, ``natural`` and scalar ``Weighted`` entries) gives exactly what
the validating Python path (``reachplan.minimum_effort._minimum_effort`` ->
``reachplan.boundary.plan``) gives: the same trajectory bit for bit, cost, boundary_weights,
formulation, condition, parameters, and the same errors for bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachplan as rp
from reachplan import boundary
from reachplan.boundary import BoundaryTrajectory
from reachplan.exceptions import (ArgumentTypeError, IllConditionedError,
                                  IllPosedProblemError, InvalidArgumentError)
from reachplan.minimum_effort import _minimum_effort, _minimum_jerk


def same_plan(fast, slow):
    assert type(fast) is type(slow)
    assert list(fast.parameters) == list(slow.parameters)
    for key in slow.parameters:
        assert fast.parameters[key] is slow.parameters[key] or \
            fast.parameters[key] == slow.parameters[key], key
        assert type(fast.parameters[key]) is type(slow.parameters[key]), key
    assert fast.model == slow.model and fast.criterion == slow.criterion
    assert repr(fast) == repr(slow)
    assert (fast.start_time, fast.duration, fast.dims, fast.is_scalar) == \
        (slow.start_time, slow.duration, slow.dims, slow.is_scalar)
    assert fast.cost() == slow.cost()
    if type(slow) is BoundaryTrajectory:
        assert list(fast.boundary_weights.items()) == list(slow.boundary_weights.items())
        assert fast.formulation == slow.formulation
        assert fast.condition == slow.condition
    t = fast.start_time + fast.duration * np.linspace(-0.1, 1.1, 31)
    for nu in range(4):
        np.testing.assert_array_equal(fast(t, nu), slow(t, nu))


def outcome(function, *args, **kwargs):
    """The result, or (exception type, message, argument) of the call."""
    try:
        return function(*args, **kwargs)
    except Exception as error:  # compared between the two paths
        return (type(error), str(error), getattr(error, "argument", None))


def same_outcome(fast, slow):
    if isinstance(slow, tuple):
        assert fast == slow
    else:
        assert not isinstance(fast, tuple), fast
        same_plan(fast, slow)


@pytest.fixture
def python_plan_forbidden(monkeypatch):
    """Make the Python planner unusable: a call that still succeeds took the compiled path."""
    def forbidden(*args, **kwargs):
        raise AssertionError("the Python boundary planner was called")
    monkeypatch.setattr(boundary, "plan", forbidden)


def test_equation_30_call_takes_the_compiled_path(python_plan_forbidden):
    w = rp.weighted(0.0, normalized_weight=12.0)
    reach = rp.minimum_effort(0.0, 0.3, 0.5, order=3, initial=[0.0, w], final=[0.0, w])
    assert type(reach) is BoundaryTrajectory
    # eq. 30 at wbar = 12: peak velocity 15 (wbar + 10) / (8 (wbar + 12)) L / T.
    assert reach(0.25, nu=1) == pytest.approx(15 * 22 / (8 * 24) * 0.3 / 0.5, rel=1e-13)
    assert dict(reach.boundary_weights) == {"initial[1]": 12.0, "final[1]": 12.0}
    assert dict(reach.parameters) == {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3,
                                      "initial": [0.0, w], "final": [0.0, w],
                                      "start_time": 0.0}
    jerk = rp.minimum_jerk(0.0, 0.3, 0.5, initial=(0.0, rp.natural), final=[0.0, w])
    assert type(jerk) is BoundaryTrajectory
    with pytest.raises(AttributeError):
        reach._condition = 1.0


def test_other_calls_still_reach_the_python_planner(python_plan_forbidden):
    w = rp.weighted(0.0, normalized_weight=12.0)
    for kwargs in (dict(initial=[0.0, rp.weighted([0.0, 1.0], 3.0)]),        # array target
                   dict(initial=np.array([0.0, 0.0]), final=[0.0, w]),       # not a list
                   dict(initial=[0.0, w], order=3.0),                        # float order
                   dict(initial=[0.0, w], start_time=np.float64(1.0)),       # NumPy scalar
                   dict(initial=rp.weighted_state([0.0], [[1.0]]))):         # matrix weight
        with pytest.raises(AssertionError, match="Python boundary planner"):
            rp.minimum_effort(0.0, 1.0, 1.0, **kwargs)


def test_fast_path_equals_the_validating_path_for_equation_30():
    for wbar in (0.0, 1.0, 6.0, 12.0, 60.0, 1000.0, math.inf):
        for w in (rp.weighted(0.0, normalized_weight=wbar), rp.weighted(0.0, wbar / 0.7)):
            kwargs = dict(order=3, initial=[0.0, w], final=[0.0, w], start_time=0.25)
            same_plan(rp.minimum_effort(0.0, 0.4, 0.7, **kwargs),
                      _minimum_effort(0.0, 0.4, 0.7, **kwargs))


def entries(order):
    """A random boundary entry for derivative 0..order-1 (plain numbers, natural, weighted)."""
    numbers = st.one_of(st.floats(min_value=-10, max_value=10, allow_nan=False),
                        st.integers(min_value=-5, max_value=5))
    weights = st.one_of(st.sampled_from([0.0, math.inf]),
                        st.floats(min_value=1e-3, max_value=1e4))
    targets = st.floats(min_value=-10, max_value=10, allow_nan=False)
    soft = st.one_of(
        st.builds(lambda t, w: rp.weighted(t, w), targets, weights),
        st.builds(lambda t, w: rp.weighted(t, normalized_weight=w), targets, weights))
    return st.one_of(numbers, st.just(rp.natural), soft)


@st.composite
def problems(draw):
    order = draw(st.integers(min_value=1, max_value=8))
    entry = entries(order)
    start, end = draw(entry), draw(entry)
    states = []
    for _ in range(2):
        kind = draw(st.sampled_from(["none", "list", "tuple", "missing"]))
        values = draw(st.lists(entry, max_size=order - 1))
        states.append({"none": None, "list": values, "tuple": tuple(values),
                       "missing": "missing"}[kind])
    duration = draw(st.one_of(st.floats(min_value=0.05, max_value=20.0),
                              st.integers(min_value=1, max_value=3)))
    start_time = draw(st.one_of(st.just("missing"), st.floats(min_value=-5, max_value=5),
                                st.integers(min_value=-2, max_value=2)))
    kwargs = {"order": order}
    for name, value in (("initial", states[0]), ("final", states[1]),
                        ("start_time", start_time)):
        if value != "missing":
            kwargs[name] = value
    return start, end, duration, kwargs


@settings(derandomize=True, deadline=None, max_examples=300)
@given(problems())
def test_fast_path_equals_the_validating_path(problem):
    start, end, duration, kwargs = problem
    same_outcome(outcome(rp.minimum_effort, start, end, duration, **kwargs),
                 outcome(_minimum_effort, start, end, duration, **kwargs))
    if kwargs["order"] == 3:
        jerk = {k: v for k, v in kwargs.items() if k != "order"}
        same_outcome(outcome(rp.minimum_jerk, start, end, duration, **jerk),
                     outcome(_minimum_jerk, start, end, duration, **jerk))


W = rp.weighted(0.0, normalized_weight=12.0)


@pytest.mark.parametrize(
    "arguments, kwargs, error, argument",
    [
        ((0.0, 1.0, 0.0), dict(initial=[0.0, W]), InvalidArgumentError, "duration"),
        ((0.0, 1.0, -1), dict(initial=[0.0, W]), InvalidArgumentError, "duration"),
        ((0.0, 1.0, math.nan), dict(initial=[0.0, W]), InvalidArgumentError, "duration"),
        ((0.0, 1.0, 1.0), dict(initial=[0.0, W], start_time=math.inf), InvalidArgumentError,
         "start_time"),
        ((0.0, 1.0, 1.0), dict(initial=[0.0, W], order=0), InvalidArgumentError, "order"),
        ((0.0, 1.0, 1.0), dict(initial=[0.0, W], order=None), InvalidArgumentError, "order"),
        ((0.0, 1.0, 1.0), dict(initial=[0.0, W], order=10**6), InvalidArgumentError, "order"),
        ((0.0, 1.0, 1.0), dict(initial=[0.0, W, 0.0]), InvalidArgumentError, "initial"),
        ((math.nan, 1.0, 1.0), dict(initial=[0.0, W]), InvalidArgumentError, "start"),
        ((0.0, 1.0, 1.0), dict(initial=[math.inf, W]), InvalidArgumentError, "initial[0]"),
        ((0.0, rp.natural, 1.0), dict(initial=[rp.natural, rp.natural],
                                      final=(rp.natural, rp.weighted(0.0, 5.0))),
         IllPosedProblemError, None),
        ((rp.natural, rp.natural, 1.0), dict(order=1), IllPosedProblemError, None),
        ((0.0, 1.0, 1.0), dict(initial=[True, W]), ArgumentTypeError, "initial[0]"),
        ((0.0, 10**400, 1.0), dict(initial=[0.0, W]), InvalidArgumentError, "end"),
        ((0.0, 1.0, 1e200), dict(initial=[0.0, W]), IllConditionedError, None),
    ],
)
def test_bad_input_raises_the_documented_errors(arguments, kwargs, error, argument):
    fast = outcome(rp.minimum_effort, *arguments, **kwargs)
    slow = outcome(_minimum_effort, *arguments, **kwargs)
    assert fast == slow
    if error is not None:
        assert fast[0] is error
        if argument is not None:
            assert fast[2] == argument


def test_weighted_scalar_checks_keep_their_errors():
    assert rp.weighted(3, 2.0) == rp.weighted(3.0, 2.0)
    for target, weight, argument in ((math.inf, 1.0, "target"), (10**400, 1.0, "target"),
                                     (0.0, -1.0, "weight"), (0.0, math.nan, "weight")):
        with pytest.raises(InvalidArgumentError) as info:
            rp.weighted(target, weight)
        assert info.value.argument == argument
    with pytest.raises(InvalidArgumentError) as info:
        rp.weighted(0.0, normalized_weight=-2.0)
    assert info.value.argument == "normalized_weight"
