"""Bad input to the boundary-condition API: clear ValueError subclasses naming the entry."""

import math

import numpy as np
import pytest

import reachplan as rp


@pytest.mark.parametrize("weight", [-1.0, math.nan, -math.inf])
def test_negative_or_nan_weights(weight):
    with pytest.raises(rp.InvalidArgumentError, match=r"weight must be >= 0") as info:
        rp.weighted(0.0, weight)
    assert info.value.argument == "weight"
    with pytest.raises(rp.InvalidArgumentError) as info:
        rp.weighted(0.0, normalized_weight=weight)
    assert info.value.argument == "normalized_weight"


def test_weighted_needs_exactly_one_weight():
    with pytest.raises(rp.InvalidArgumentError, match="exactly one"):
        rp.weighted(0.0)
    with pytest.raises(rp.InvalidArgumentError, match="exactly one"):
        rp.weighted(0.0, 1.0, normalized_weight=1.0)
    with pytest.raises(rp.ArgumentTypeError, match="target must be a real number"):
        rp.weighted(rp.natural, 1.0)
    with pytest.raises(rp.InvalidArgumentError, match="target must be finite"):
        rp.weighted(math.inf, 1.0)


def test_array_weight_is_for_plan_batch_only():
    with pytest.raises(rp.InvalidArgumentError, match="plan_batch") as info:
        rp.minimum_effort(0.0, 1.0, 1.0, initial=[0.0, rp.weighted(0.0, [1.0, 2.0])])
    assert info.value.argument == "initial[1].weight"


@pytest.mark.parametrize("matrix, message", [
    ([[1.0, 2.0], [0.0, 1.0]], "symmetric"),
    ([[1.0, 2.0], [2.0, 1.0]], "positive semi-definite"),
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "2 x 2"),
    ([[1.0, math.nan], [math.nan, 1.0]], "finite"),
])
def test_bad_weight_matrices(matrix, message):
    with pytest.raises(rp.InvalidArgumentError, match=message) as info:
        rp.weighted_state([0.0, 0.0], matrix)
    assert info.value.argument == "weight_matrix"


def test_weight_matrix_orders_must_exist():
    state = rp.weighted_state([0.0, 0.0], np.eye(2), orders=[2, 3])
    with pytest.raises(rp.InvalidArgumentError, match="order - 1 = 2") as info:
        rp.minimum_effort(0.0, 1.0, 1.0, order=3, final=state)
    assert info.value.argument == "final.orders"
    with pytest.raises(rp.InvalidArgumentError, match="distinct"):
        rp.weighted_state([0.0, 0.0], np.eye(2), orders=[1, 1])


@pytest.mark.parametrize("call, argument, error", [
    (lambda: rp.minimum_effort(0.0, 1.0, rp.natural, initial=[rp.natural]), "duration",
     rp.ArgumentTypeError),
    (lambda: rp.beta_profile(rp.natural, 1.0, 1.0, a=2, b=3), "start", rp.ArgumentTypeError),
    (lambda: rp.minimum_effort(0.0, 1.0, 1.0, order=2.5, initial=[rp.natural]), "order",
     rp.InvalidArgumentError),
    (lambda: rp.minimum_effort(0.0, 1.0, 1.0, start_time=rp.natural, initial=[rp.natural]),
     "start_time", rp.ArgumentTypeError),
    (lambda: rp.minimum_effort(0.0, rp.weighted(1.0, 1.0), 1.0, order=3,
                               final=[rp.weighted_state([0.0], [[1.0]])]), "final[0]",
     rp.InvalidArgumentError),
])
def test_natural_where_a_value_is_required(call, argument, error):
    # natural where a number is required is a wrong type; where a value breaks a
    # requirement (an integer order), a wrong value.
    with pytest.raises(error) as info:
        call()
    assert info.value.argument == argument


def test_ill_posed_requests_say_which_orders_to_fix():
    with pytest.raises(rp.IllPosedProblemError) as info:
        rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[rp.natural, rp.natural],
                          final=[rp.natural, rp.natural])
    message = str(info.value)
    assert "order 3" in message and "velocity at the start (initial[0])" in message
    assert info.value.argument == "initial[0]"
    assert isinstance(info.value, ValueError)
    # Minimum snap with only positions fixed: two more orders are needed.
    with pytest.raises(rp.IllPosedProblemError, match="velocity at the start .* and the velocity at the end"):
        rp.minimum_effort(0.0, 1.0, 1.0, order=4, initial=[rp.natural] * 3, final=[rp.natural] * 3)
    # Nothing constrained at all.
    with pytest.raises(rp.IllPosedProblemError, match="no constrained boundary entry"):
        rp.minimum_effort(rp.natural, rp.natural, 1.0, order=1)
    # A zero weight is natural: still ill-posed.
    with pytest.raises(rp.IllPosedProblemError):
        rp.minimum_effort(0.0, rp.weighted(1.0, 0.0), 1.0, order=2,
                          initial=[rp.natural], final=[rp.natural])


def test_rank_deficient_matrix_weight_counts_its_range_only():
    # W = v v^T with v = (1, -1) over (position, velocity) at the end constrains x - x' only.
    state = rp.weighted_state([1.0, 0.0], [[1.0, -1.0], [-1.0, 1.0]], orders=[0, 1])
    reach = rp.minimum_effort(0.0, rp.natural, 1.0, order=2, initial=[0.0], final=state)
    assert np.isfinite(reach.cost())
    with pytest.raises(rp.IllPosedProblemError):
        rp.minimum_effort(0.0, rp.natural, 1.0, order=3, initial=[rp.natural, rp.natural],
                          final=rp.weighted_state([1.0, 0.0], [[1.0, -1.0], [-1.0, 1.0]],
                                                  orders=[0, 1]))


def test_out_of_contract_orders_raise_ill_conditioned():
    """Very high orders with free high derivatives cannot meet the contract in float64."""
    n = 30
    with pytest.raises(rp.IllConditionedError, match="float64") as info:
        rp.minimum_effort(0.0, 1.0, 1.0, order=n, initial=[0.0] * 10 + [rp.natural] * (n - 11),
                          final=[0.0] * 10 + [rp.weighted(0.0, 1.0)] * (n - 11))
    assert isinstance(info.value, ValueError)


def test_wrong_number_of_entries():
    with pytest.raises(rp.InvalidArgumentError, match="at most order - 1 = 2") as info:
        rp.minimum_effort(0.0, 1.0, 1.0, order=3, initial=[0.0, 0.0, rp.natural])
    assert info.value.argument == "initial"
    with pytest.raises(rp.InvalidArgumentError, match="one value per axis"):
        rp.minimum_effort([0.0, 0.0], [1.0, 1.0], 1.0, order=3,
                          initial=[rp.weighted([0.0, 0.0, 0.0], 1.0)])


def test_plan_batch_bad_input():
    with pytest.raises(rp.InvalidArgumentError, match="duration must be positive"):
        rp.plan_batch(0.0, [1.0, 2.0], [1.0, -1.0], initial=[0.0, rp.natural], final=[0.0, rp.natural])
    with pytest.raises(rp.InvalidArgumentError, match="one value per plan"):
        rp.plan_batch(0.0, [1.0, 2.0], [1.0, 2.0, 3.0])
    # A zero weight in plan 1 leaves it ill-posed; the error names the plan.
    with pytest.raises(rp.IllPosedProblemError, match=r"plan 1: ") as info:
        rp.plan_batch(rp.natural, [1.0, 2.0], 1.0, order=2,
                      initial=[rp.weighted(0.0, [1.0, 0.0])], final=[rp.natural])
    with pytest.raises(rp.IllPosedProblemError, match="plan 0"):
        rp.plan_batch(0.0, [1.0, 2.0], 1.0, initial=[rp.natural, rp.natural],
                      final=[rp.natural, rp.natural])
    assert info.value.argument is not None


def test_plan_batch_names_the_first_plan_with_a_bad_weight():
    # The normalised weights of large batches are computed in parallel blocks: the error is
    # still the first failing plan's (wbar = w T of the acceleration overflows in plans 5 and
    # 70000).
    duration = np.full(100_000, 0.5)
    duration[[5, 70000]] = [1e300, 1e299]
    entry = rp.weighted(0.0, 1e10)
    with pytest.raises(rp.IllConditionedError, match=r"in plan 5\b") as info:
        rp.plan_batch(0.0, 1.0, duration, initial=[0.0, entry])
    assert info.value.argument == "initial[1].weight"
    duration[5] = 0.5
    with pytest.raises(rp.IllConditionedError, match=r"in plan 70000\b"):
        rp.plan_batch(0.0, 1.0, duration, initial=[0.0, entry])
