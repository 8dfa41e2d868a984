"""The compiled fast path of ``reachplan.minimum_time`` (1-D, plain numbers, a bound) gives the
same trajectory and bang-bang data as the validating Python implementation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachplan as rp
from reachplan.minimum_time import MinimumTimeTrajectory, _minimum_time

finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(start=finite, distance=st.floats(1e-4, 1e3) | st.floats(-1e3, -1e-4),
       order=st.integers(1, 12), bound=st.floats(1e-3, 1e6), start_time=finite)
def test_fast_and_general_paths_agree(start, distance, order, bound, start_time):
    end = start + distance
    if end == start:
        return
    fast = rp.minimum_time(start, end, order=order, max_control=bound, start_time=start_time)
    general = _minimum_time(start, end, order=order, max_control=bound, start_time=start_time)
    assert type(fast) is type(general) is MinimumTimeTrajectory
    assert fast.duration == general.duration and fast.start_time == general.start_time
    assert dict(fast.parameters) == dict(general.parameters)
    assert fast.criterion == general.criterion and fast.cost() == general.cost()
    np.testing.assert_array_equal(fast.switch_times, general.switch_times)
    np.testing.assert_array_equal(fast.control_signs, general.control_signs)
    assert fast.max_control == general.max_control == bound
    assert fast.control_magnitude == general.control_magnitude
    t = np.linspace(start_time - 0.1, fast.end_time + 0.1, 101)
    for nu in range(order + 2):
        np.testing.assert_array_equal(fast(t, nu), general(t, nu))


def test_every_other_call_takes_the_validating_path():
    # Vectors, duration, numpy scalars and invalid values all give the documented results.
    reach = rp.minimum_time([0.0, 0.0], [0.3, 0.1], order=3, max_control=40.0)
    assert isinstance(reach, MinimumTimeTrajectory) and reach.dims == 2
    by_duration = rp.minimum_time(0.0, 0.3, order=3, duration=reach.duration)
    assert by_duration.max_control == pytest.approx(40.0, rel=1e-14)
    assert rp.minimum_time(np.float64(0.0), 0.3, max_control=np.float64(40.0)).duration == \
        pytest.approx(reach.duration, rel=1e-15)
    for kwargs, argument in (({"max_control": -1.0}, "max_control"),
                             ({"max_control": float("nan")}, "max_control"),
                             ({"max_control": 1.0, "order": 0}, "order"),
                             ({"max_control": 1.0, "order": 2.5}, "order"),
                             ({}, "max_control"),
                             ({"max_control": 1.0, "duration": 1.0}, "max_control")):
        with pytest.raises(rp.InvalidArgumentError) as info:
            rp.minimum_time(0.0, 0.3, **kwargs)
        assert info.value.argument == argument
    with pytest.raises(rp.InvalidArgumentError) as info:
        rp.minimum_time(0.3, 0.3, max_control=1.0)
    assert info.value.argument == "end"


def test_fast_path_objects_hold_equal_parameters():
    # Exact floats are kept as values (no reference held), other numbers as given.
    reach = rp.minimum_time(0, 0.5, order=4, max_control=2)
    assert dict(reach.parameters) == {"start": 0, "end": 0.5, "order": 4, "max_control": 2,
                                      "duration": None, "start_time": 0.0}
    assert [type(v) for v in reach.parameters.values()] == [int, float, int, int, type(None),
                                                           float]
    assert reach.model == "minimum_time" and reach._extra is None
    assert reach.order == 4 and reach.max_control == 2.0
