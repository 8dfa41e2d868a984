"""Bad input: every public function of Section II raises a reachplan.exceptions class
(ValueError or TypeError subclass) whose message names the argument, the requirement and the
value, with ``.argument`` set."""

from __future__ import annotations

import math

import numpy as np
import pytest

import reachplan as rp
from reachplan import ArgumentTypeError, InvalidArgumentError

GOOD = dict(start=0.0, end=1.0, duration=1.0)


def _raises(kind, argument, call, *fragments):
    with pytest.raises(kind) as info:
        call()
    error = info.value
    assert isinstance(error, rp.ReachplanError)
    assert isinstance(error, ValueError if kind is not ArgumentTypeError else TypeError)
    assert error.argument == argument, (error.argument, str(error))
    message = str(error)
    assert message.startswith(argument), message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    return error


@pytest.mark.parametrize("duration", [0.0, -1.0, math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("model", ["minimum_effort", "minimum_jerk", "beta_profile"])
def test_duration_must_be_positive_and_finite(model, duration):
    extra = {"a": 2.0, "b": 3.0} if model == "beta_profile" else {}
    call = lambda: getattr(rp, model)(0.0, 1.0, duration, **extra)  # noqa: E731
    _raises(InvalidArgumentError, "duration", call, "positive", repr(float(duration)))


@pytest.mark.parametrize("name, value", [("start", math.nan), ("end", math.inf),
                                         ("start", [0.0, math.nan]), ("end", [1.0, -math.inf])])
def test_positions_must_be_finite(name, value):
    kwargs = dict(GOOD)
    kwargs[name] = value
    _raises(InvalidArgumentError, name, lambda: rp.minimum_effort(**kwargs), "finite")
    _raises(InvalidArgumentError, name, lambda: rp.beta_profile(**kwargs, a=2, b=2), "finite")


@pytest.mark.parametrize("value", ["0", None, [[0.0, 1.0]], object()])
def test_positions_must_be_numbers(value):
    error = pytest.raises(rp.ReachplanError, rp.minimum_effort, value, 1.0, 1.0).value
    assert error.argument == "start" and str(error).startswith("start must ")


def test_start_time_must_be_finite():
    _raises(InvalidArgumentError, "start_time",
            lambda: rp.minimum_effort(0, 1, 1, start_time=math.nan), "finite", "nan")


@pytest.mark.parametrize("order", [0, -1, 0.5, 0.999, math.nan, math.inf, 101, 1000.5])
def test_order_range(order):
    _raises(InvalidArgumentError, "order", lambda: rp.minimum_effort(**GOOD, order=order),
            "order must be")


@pytest.mark.parametrize("order", ["3", None, True, False, [3], 3 + 0j])
def test_order_must_be_a_real_number(order):
    _raises(ArgumentTypeError, "order", lambda: rp.minimum_effort(**GOOD, order=order),
            "real number", repr(order))


def test_numpy_orders_are_accepted():
    assert rp.minimum_effort(**GOOD, order=np.int64(4))(0.5, 1) == pytest.approx(2.1875)
    assert rp.minimum_effort(**GOOD, order=np.float64(4.0))(0.5, 1) == pytest.approx(2.1875)


@pytest.mark.parametrize("name", ["initial", "final"])
def test_non_integer_order_takes_no_boundary_states(name):
    _raises(InvalidArgumentError, name,
            lambda: rp.minimum_effort(**GOOD, order=3.5, **{name: [0.3]}),
            "non-integer order", "3.5")
    # Explicit rest is fine.
    rp.minimum_effort(**GOOD, order=3.5, **{name: [0.0, 0.0]})


@pytest.mark.parametrize("name", ["initial", "final"])
def test_at_most_order_minus_one_boundary_values(name):
    _raises(InvalidArgumentError, name,
            lambda: rp.minimum_effort(**GOOD, order=3, **{name: [0.1, 0.2, 0.3]}),
            "at most order - 1 = 2", "got 3")
    _raises(InvalidArgumentError, name,
            lambda: rp.minimum_effort(**GOOD, order=1, **{name: [0.1]}), "order - 1 = 0")


def test_mismatched_dimensions():
    _raises(InvalidArgumentError, "end", lambda: rp.minimum_effort([0, 0], [1, 1, 1], 1.0),
            "as many axes as start (2)", "3")
    _raises(InvalidArgumentError, "end", lambda: rp.beta_profile([0, 0], [1, 1, 1], 1.0, a=2,
                                                                 b=2), "(2)")
    _raises(InvalidArgumentError, "initial[1]",
            lambda: rp.minimum_effort([0, 0], [1, 1], 1.0, initial=[0.0, [1, 2, 3]]),
            "one value per axis (2)", "3 values")
    _raises(InvalidArgumentError, "final[0]",
            lambda: rp.minimum_effort([0, 0, 0], [1, 1, 1], 1.0, final=[[1, 2]]), "(3)")
    _raises(InvalidArgumentError, "start", lambda: rp.minimum_effort([], [], 1.0), "non-empty")
    _raises(InvalidArgumentError, "start",
            lambda: rp.minimum_effort(np.zeros((2, 2)), np.ones((2, 2)), 1.0), "1-D")


def test_boundary_values_must_be_finite_numbers():
    _raises(InvalidArgumentError, "initial[0]",
            lambda: rp.minimum_effort(**GOOD, initial=[math.nan]), "finite")
    _raises(InvalidArgumentError, "final[1]",
            lambda: rp.minimum_effort([0, 0], [1, 1], 1.0, final=[0.0, [1.0, math.inf]]),
            "finite")
    _raises(ArgumentTypeError, "initial[0]", lambda: rp.minimum_effort(**GOOD, initial=["x"]))


@pytest.mark.parametrize("nu", [-1, -10])
def test_negative_nu(nu):
    reach = rp.minimum_jerk(0, 1, 1)
    _raises(InvalidArgumentError, "nu", lambda: reach(0.5, nu), ">= 0", str(nu))
    _raises(InvalidArgumentError, "nu", lambda: reach(np.array([0.5]), nu), ">= 0")


@pytest.mark.parametrize("nu", [1.5, 1.0, "1", None, True])
def test_non_integer_nu(nu):
    reach = rp.minimum_jerk([0, 0], [1, 1], 1)
    _raises(ArgumentTypeError, "nu", lambda: reach(0.5, nu), "integer", repr(nu))


@pytest.mark.parametrize("a, b, bad", [(0.5, 2.0, "a"), (2.0, 0.999, "b"), (math.nan, 2.0, "a"),
                                       (2.0, math.inf, "b"), (-3.0, 2.0, "a")])
def test_beta_shapes(a, b, bad):
    _raises(InvalidArgumentError, bad, lambda: rp.beta_profile(0, 1, 1, a=a, b=b), ">= 1")


@pytest.mark.parametrize("a", ["2", None, True, [2.0]])
def test_beta_shape_types(a):
    _raises(ArgumentTypeError, "a", lambda: rp.beta_profile(0, 1, 1, a=a, b=2.0), "real number")


def test_times_must_be_numbers():
    reach = rp.minimum_jerk(0, 1, 1)
    _raises(ArgumentTypeError, "t", lambda: reach("soon"))
    _raises(ArgumentTypeError, "t", lambda: reach([0.1, "x"]))


def test_sampling_arguments():
    reach = rp.minimum_jerk(0, 1, 1)
    _raises(InvalidArgumentError, "rate", lambda: reach.sample(0.0), "positive")
    _raises(InvalidArgumentError, "rate", lambda: reach.to_dataframe(math.nan), "positive")
    _raises(InvalidArgumentError, "max_derivative", lambda: reach.sample(10, max_derivative=-1))


def test_errors_are_catchable_as_builtins():
    with pytest.raises(ValueError):
        rp.minimum_effort(0, 1, -1)
    with pytest.raises(TypeError):
        rp.minimum_effort(0, 1, 1, order="three")
