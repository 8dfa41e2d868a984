"""The compiled fast paths (planning a 1-D rest-to-rest movement, evaluating at one float time)
give exactly what the validating Python paths give."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachplan as rp
from reachplan import _core
from reachplan.exceptions import ArgumentTypeError, InvalidArgumentError
from reachplan.minimum_effort import _minimum_effort, _minimum_jerk
from reachplan.trajectory import Trajectory

finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
durations = st.floats(min_value=1e-2, max_value=1e2)


def same_trajectory(fast, slow):
    assert type(fast) is Trajectory and type(slow) is Trajectory
    assert dict(fast.parameters) == dict(slow.parameters)
    assert [type(v) for v in fast.parameters.values()] == \
        [type(v) for v in slow.parameters.values()]
    assert fast.model == slow.model and fast.criterion == slow.criterion
    assert repr(fast) == repr(slow)
    assert fast.cost() == slow.cost() or (math.isnan(fast.cost()) and math.isnan(slow.cost()))
    assert (fast.start_time, fast.duration, fast.dims, fast.is_scalar) == \
        (slow.start_time, slow.duration, slow.dims, slow.is_scalar)
    t = fast.start_time + fast.duration * np.linspace(-0.1, 1.1, 25)
    for nu in range(4):
        np.testing.assert_array_equal(fast(t, nu), slow(t, nu))


@settings(derandomize=True, deadline=None, max_examples=60)
@given(start=finite, end=finite, duration=durations, start_time=finite,
       order=st.integers(min_value=1, max_value=30))
def test_fast_planning_equals_the_validating_path(start, end, duration, start_time, order):
    same_trajectory(rp.minimum_effort(start, end, duration, order=order, start_time=start_time),
                    _minimum_effort(start, end, duration, order=order, start_time=start_time))
    same_trajectory(rp.minimum_jerk(start, end, duration, start_time=start_time),
                    _minimum_jerk(start, end, duration, start_time=start_time))


def test_fast_planning_keeps_integer_arguments_as_given():
    reach = rp.minimum_jerk(0, 1, 2)
    assert dict(reach.parameters) == {"start": 0, "end": 1, "duration": 2.0, "order": 3,
                                      "start_time": 0.0}
    assert type(reach.parameters["start"]) is int
    same_trajectory(reach, _minimum_jerk(0, 1, 2))


@pytest.mark.parametrize(
    "arguments, error, argument",
    [
        ((0.0, 1.0, 0.0), InvalidArgumentError, "duration"),
        ((0.0, 1.0, -1), InvalidArgumentError, "duration"),
        ((0.0, math.inf, 1.0), InvalidArgumentError, "end"),
        ((math.nan, 1.0, 1.0), InvalidArgumentError, "start"),
        ((0.0, 1.0, math.nan), InvalidArgumentError, "duration"),
        ((True, 1.0, 1.0), ArgumentTypeError, "start"),
        (("0", 1.0, 1.0), ArgumentTypeError, "start"),
        ((0.0, 1.0, 10**400), InvalidArgumentError, "duration"),
    ],
)
def test_invalid_plain_numbers_fall_back_to_the_documented_errors(arguments, error, argument):
    for plan in (rp.minimum_jerk, rp.minimum_effort):
        with pytest.raises(error) as caught:
            plan(*arguments)
        assert caught.value.argument == argument


def test_invalid_order_and_start_time_fall_back_to_the_documented_errors():
    for order, error in ((0, InvalidArgumentError), (rp.MAX_ORDER + 1, InvalidArgumentError),
                         (-3, InvalidArgumentError), ("3", ArgumentTypeError),
                         (None, ArgumentTypeError)):
        with pytest.raises(error) as caught:
            rp.minimum_effort(0.0, 1.0, 1.0, order=order)
        assert caught.value.argument == "order"
    with pytest.raises(InvalidArgumentError) as caught:
        rp.minimum_jerk(0.0, 1.0, 1.0, start_time=math.inf)
    assert caught.value.argument == "start_time"


def test_other_arguments_take_the_general_path():
    # Real order, NumPy scalars, vectors, boundary states: same results as the Python path.
    same_trajectory(rp.minimum_effort(0.0, 1.0, 1.0, order=3.5),
                    _minimum_effort(0.0, 1.0, 1.0, order=3.5))
    same_trajectory(rp.minimum_effort(np.float64(0.0), 1.0, 1.0, order=np.int64(4)),
                    _minimum_effort(np.float64(0.0), 1.0, 1.0, order=np.int64(4)))
    same_trajectory(rp.minimum_jerk([0.0, 1.0], [1.0, 0.0], 1.0),
                    _minimum_jerk([0.0, 1.0], [1.0, 0.0], 1.0))
    same_trajectory(rp.minimum_jerk(0.0, 1.0, 1.0, initial=[0.5], final=None),
                    _minimum_jerk(0.0, 1.0, 1.0, initial=[0.5]))


def test_public_planners_document_their_signature():
    import inspect

    assert str(inspect.signature(rp.minimum_effort)) == \
        "(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0)"
    assert str(inspect.signature(rp.minimum_jerk)) == \
        "(start, end, duration, *, initial=None, final=None, start_time=0.0)"
    assert "Parameters" in rp.minimum_effort.__doc__ and "order" in rp.minimum_effort.__doc__


@settings(derandomize=True, deadline=None, max_examples=60)
@given(t=st.floats(min_value=-2.0, max_value=3.0), nu=st.integers(min_value=0, max_value=6))
def test_scalar_call_fast_path_equals_array_evaluation(t, nu):
    for reach in (rp.minimum_effort(0.2, -0.4, 0.7, order=4, start_time=0.1),
                  rp.beta_profile(0.0, 1.0, 1.0, a=2.5, b=3.5)):
        fast = reach(t, nu)
        assert type(fast) is float
        assert fast == float(reach(np.array([t]), nu)[0]) == reach(np.float64(t), nu)
    planar = rp.minimum_jerk([0.0, 1.0], [0.5, 0.0], 1.0)
    np.testing.assert_array_equal(planar(t, nu), planar(np.array([t]), nu)[0])


def test_call_arguments_are_validated_on_every_path():
    reach = rp.minimum_jerk(0.0, 1.0, 1.0)
    assert math.isnan(reach(math.nan))
    assert reach(0.5, nu=1) == pytest.approx(15 / 8)
    for nu, error in ((-1, InvalidArgumentError), (True, ArgumentTypeError),
                      (1.0, ArgumentTypeError), ("1", ArgumentTypeError)):
        with pytest.raises(error) as caught:
            reach(0.5, nu)
        assert caught.value.argument == "nu"
    with pytest.raises(InvalidArgumentError) as caught:
        reach(0.5, out=np.empty(1))
    assert caught.value.argument == "out"
    with pytest.raises(ArgumentTypeError):
        reach("soon")


def test_trajectory_constructor_wraps_a_compiled_trajectory():
    core = _core.minimum_effort_rest_to_rest([0.0], [2.0], 0.0, 1.0, 3)
    reach = Trajectory(core, scalar=True, model="custom", parameters={"x": 1},
                       criterion="something")
    assert isinstance(reach, Trajectory) and reach._core is reach
    assert reach.model == "custom" and dict(reach.parameters) == {"x": 1}
    assert reach.criterion == "something" and reach(0.5, 1) == pytest.approx(15 / 8 * 2)
    with pytest.raises(TypeError):
        reach.parameters["x"] = 2     # read-only mapping
    for name in ("duration", "model", "anything"):
        with pytest.raises(AttributeError):
            setattr(reach, name, 1)
    with pytest.raises(ValueError):
        Trajectory(_core.minimum_effort_rest_to_rest([0.0, 0.0], [1.0, 1.0], 0.0, 1.0, 3),
                   scalar=True, model="m", parameters={}, criterion="")


def test_the_trajectory_class_must_subclass_the_compiled_base():
    with pytest.raises(TypeError):
        _core._set_trajectory_class(dict)


def test_large_arrays_allocating_and_preallocated_paths_agree():
    # 2^20 + a few samples: the parallel kernel, streaming stores into a new array, and
    # normal stores into out= must write identical values; independent check: the closed
    # form of minimum jerk, x = L (10 s^3 - 15 s^4 + 6 s^5).
    reach = rp.minimum_jerk(0.0, 0.3, 0.5)
    t = np.linspace(-0.01, 0.51, (1 << 20) + 5)
    fresh = reach(t)
    out = np.empty_like(t)
    assert reach(t, out=out) is out
    np.testing.assert_array_equal(fresh, out)
    s = np.clip(t / 0.5, 0.0, 1.0)
    np.testing.assert_allclose(fresh, 0.3 * s**3 * (10 - 15 * s + 6 * s * s), rtol=0,
                               atol=2e-15)


@pytest.mark.parametrize("order", [1, 3, 7, 12, 20, 30, 40])
def test_fused_kernel_against_mpmath(order):
    # Reference: the regularized incomplete Beta function I_tau(n, n) and its derivative
    # tau^(n-1) (1-tau)^(n-1) / B(n, n), mpmath at 40 digits. Contract: 1e-12 of the distance.
    import mpmath

    mpmath.mp.dps = 40
    tau = np.linspace(0.0, 1.0, 21)
    reach = rp.minimum_effort(0.0, 1.0, 1.0, order=order)
    position = [float(mpmath.betainc(order, order, 0, mpmath.mpf(x), regularized=True))
                for x in tau]
    velocity = [float(mpmath.mpf(x) ** (order - 1) * (1 - mpmath.mpf(x)) ** (order - 1)
                      / mpmath.beta(order, order)) for x in tau]
    np.testing.assert_allclose(reach(tau), position, rtol=0, atol=1e-14)
    np.testing.assert_allclose(reach(tau, 1), velocity, rtol=0, atol=1e-14 * max(velocity))
