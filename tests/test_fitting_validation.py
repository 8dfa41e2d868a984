"""Bad arguments to the fitting API: every public entry raises a documented exception of
reachplan.exceptions naming the argument, before any fit runs; never a nonsense result with
status ok, never KeyError / AttributeError / a silent coercion."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pandas as pd
import pytest

import reachplan as rp
from reachplan.exceptions import ArgumentTypeError, InvalidArgumentError, ReachplanError
from reachplan.fitting.options import FitOptions, PreprocessingOptions, SegmentationOptions
from reachplan.fitting.synthetic import synthetic_recording


@pytest.fixture(scope="module")
def movement():
    trajectory = rp.beta_profile([0.0, 0.0], [0.25, 0.1], 0.55, a=2.2, b=3.6, start_time=0.6)
    return synthetic_recording(trajectory, rate=200.0, noise=0.0002, rng=3)


@pytest.fixture(scope="module")
def result(movement):
    return rp.fit(*movement, model="beta_profile")


# ------------------------------------------------------------------------------ model names
def test_beta_profile_is_the_model_name_and_beta_is_gone(movement):
    assert list(rp.fitting.MODELS) == ["minimum_jerk", "minimum_effort", "beta_profile",
                                       "weighted", "minimum_time"]
    assert rp.fitting.batch.DEFAULT_MODELS == ("minimum_jerk", "minimum_effort", "beta_profile")
    with pytest.raises(InvalidArgumentError) as info:
        rp.fit(*movement, model="beta")
    message = str(info.value)
    assert info.value.argument == "model" and "got 'beta'" in message
    for name in rp.fitting.MODELS:
        assert repr(name) in message
    with pytest.raises(ArgumentTypeError, match="model must be a model name"):
        rp.fit(*movement, model=None)
    with pytest.raises(InvalidArgumentError, match="got 'beta'"):
        rp.compare(*movement, models=["minimum_jerk", "beta"], progress=False)
    with pytest.raises(InvalidArgumentError, match="got 'beta'"):
        rp.fit_batch([movement], model="beta", progress=False)


def test_result_tables_use_the_model_name(movement):
    table = rp.compare(*movement, models=["beta_profile"], progress=False)
    assert list(table["model"]) == ["beta_profile"]
    assert rp.summarize(table).index.tolist() == ["beta_profile"]


# ------------------------------------------------------------------------------ fixed / bounds
BAD_FIXED = [
    ("minimum_jerk", {"duration": -0.5}, InvalidArgumentError, "fixed['duration'] must be a finite real number > 0, got -0.5"),
    ("minimum_jerk", {"duration": 0.0}, InvalidArgumentError, "fixed['duration']"),
    ("minimum_jerk", {"duration": math.inf}, InvalidArgumentError, "fixed['duration']"),
    ("minimum_jerk", {"start_time": math.nan}, InvalidArgumentError, "fixed['start_time'] must be a finite real number, got nan"),
    ("minimum_jerk", {"amplitude": -0.2}, InvalidArgumentError, "fixed['amplitude']"),
    ("weighted", {"normalized_weight": -1.0}, InvalidArgumentError, "fixed['normalized_weight'] must be a finite real number >= 0"),
    ("minimum_effort", {"order": 0.5}, InvalidArgumentError, "fixed['order'] must be a finite real number from 1 to 100, got 0.5"),
    ("minimum_effort", {"order": 101.0}, InvalidArgumentError, "fixed['order']"),
    ("minimum_time", {"order": 0}, InvalidArgumentError, "fixed['order'] must be an integer from 1 to 30"),
    ("minimum_time", {"order": 31}, InvalidArgumentError, "fixed['order']"),
    ("minimum_time", {"order": 3.5}, ArgumentTypeError, "fixed['order'] must be an integer"),
    ("beta_profile", {"a": 0.9}, InvalidArgumentError, "fixed['a'] must be a finite real number >= 1"),
    ("beta_profile", {"a": "2"}, ArgumentTypeError, "fixed['a'] must be a real number"),
    ("beta_profile", {"b": True}, ArgumentTypeError, "fixed['b'] must be a real number"),
    ("beta_profile", {"b": None}, ArgumentTypeError, "fixed['b']"),
    ("beta_profile", {"start": [0.0, math.nan]}, InvalidArgumentError, "fixed['start'] must be finite"),
    ("beta_profile", {"end": "origin"}, ArgumentTypeError, "fixed['end']"),
    ("beta_profile", {"end": [0.0, 0.0, 0.0]}, InvalidArgumentError, "one value per axis (2)"),
    ("beta_profile", {"order": 3}, InvalidArgumentError, "unknown parameter 'order'"),
    ("beta_profile", [("a", 2.0)], ArgumentTypeError, "fixed must be a mapping"),
    ("beta_profile", {1: 2.0}, ArgumentTypeError, "fixed keys must be parameter names"),
]


@pytest.mark.parametrize("model, fixed, error, text", BAD_FIXED)
def test_bad_fixed_values_raise_before_fitting(movement, model, fixed, error, text):
    with pytest.raises(error) as info:
        rp.fit(*movement, model=model, fixed=fixed)
    assert text in str(info.value)
    assert type(info.value) is error  # not a subclass such as DataError from a failed fit


BAD_BOUNDS = [
    ({"a": (3.0, 2.0)}, InvalidArgumentError, "bounds['a'] must be a pair (low, high) with low < high"),
    ({"a": (2.0, 2.0)}, InvalidArgumentError, "low < high"),
    ({"a": (math.nan, 2.0)}, InvalidArgumentError, "bounds['a']"),
    ({"a": (0.5, 2.0)}, InvalidArgumentError, "bounds['a'] must lie inside the domain of a ([1, inf])"),
    ({"duration": (-1.0, 1.0)}, InvalidArgumentError, "bounds['duration'] must lie inside the domain"),
    ({"amplitude": (-1.0, 1.0)}, InvalidArgumentError, "bounds['amplitude']"),
    ({"a": 2.0}, ArgumentTypeError, "bounds['a'] must be a pair (low, high) of real numbers"),
    ({"a": (1.0, 2.0, 3.0)}, ArgumentTypeError, "bounds['a'] must be a pair"),
    ({"a": ("1", "2")}, ArgumentTypeError, "bounds['a'] must be a pair (low, high) of real numbers"),
    ({"a": "12"}, ArgumentTypeError, "bounds['a']"),
    ({"start": (0.0, 1.0)}, InvalidArgumentError, "take no bounds"),
    ({"order": (1.0, 3.0)}, InvalidArgumentError, "unknown parameter 'order'"),
    ({"duration": (0.3, 0.6), "end_time": (0.5, 2.0)}, InvalidArgumentError, "bound one of end_time or duration"),
    ({"start_time": (0.0, 5.0), "end_time": (0.0, 5.0)}, InvalidArgumentError, "keep start_time below end_time"),
]


@pytest.mark.parametrize("bounds, error, text", BAD_BOUNDS)
def test_bad_bounds_raise_before_fitting(movement, bounds, error, text):
    with pytest.raises(error) as info:
        rp.fit(*movement, model="beta_profile", bounds=bounds)
    assert text in str(info.value)
    assert type(info.value) is error


def test_discrete_bounds_must_hold_an_integer(movement):
    with pytest.raises(InvalidArgumentError, match=r"bounds\['order'\] must hold an integer"):
        rp.fit(*movement, model="minimum_time", bounds={"order": (3.2, 3.8)})
    with pytest.raises(InvalidArgumentError, match=r"bounds\['order'\] must lie inside"):
        rp.fit(*movement, model="minimum_time", bounds={"order": (2, 40)})


@pytest.mark.parametrize("initial, error, text", [
    ({"duration": -0.3}, InvalidArgumentError, "initial['duration'] must be a finite real number > 0"),
    ({"a": "3"}, ArgumentTypeError, "initial['a'] must be a real number"),
    ({"start": 0.0}, InvalidArgumentError, "need no starting value"),
    ({"order": 3.0}, InvalidArgumentError, "unknown parameter 'order'"),
])
def test_bad_initial_values(movement, initial, error, text):
    with pytest.raises(error) as info:
        rp.fit(*movement, model="beta_profile", initial=initial)
    assert text in str(info.value)


def test_valid_edge_values_are_accepted(movement):
    # the ends of the domains are allowed; a fixed integer order of the minimum-time model
    result = rp.fit(*movement, model="beta_profile", bounds={"a": (1.0, 8.0),
                                                             "amplitude": (0.0, math.inf)})
    assert result.converged and 1.0 <= result.params["a"] <= 8.0
    result = rp.fit(*movement, model="minimum_time", fixed={"order": np.int64(3)})
    assert result.params["order"] == 3 and "order" in result.fixed


# ------------------------------------------------------------------------------ option types
@pytest.mark.parametrize("options, error, argument", [
    ({"filter_model": "no"}, ArgumentTypeError, "filter_model"),
    ({"filter_model": 0}, ArgumentTypeError, "filter_model"),
    ({"covariance": 1}, ArgumentTypeError, "covariance"),
    ({"covariance": "bootstrap"}, InvalidArgumentError, "covariance"),
    ({"margin": "0.5"}, ArgumentTypeError, "margin"),
    ({"margin": -0.1}, InvalidArgumentError, "margin"),
    ({"cutoff": "10"}, ArgumentTypeError, "cutoff"),
    ({"cutoff": -3.0}, InvalidArgumentError, "cutoff"),
    ({"rate": "200"}, ArgumentTypeError, "rate"),
    ({"filter_order": 2.0}, ArgumentTypeError, "filter_order"),
    ({"filter_order": "2"}, ArgumentTypeError, "filter_order"),
    ({"max_gap": "0.1"}, ArgumentTypeError, "max_gap"),
    ({"differentiation": 1}, ArgumentTypeError, "differentiation"),
    ({"differentiation": "spline"}, InvalidArgumentError, "differentiation"),
    ({"threshold": "0.05"}, ArgumentTypeError, "threshold"),
    ({"threshold": 1.5}, InvalidArgumentError, "threshold"),
    ({"min_duration": "0.1"}, ArgumentTypeError, "min_duration"),
    ({"dwell": "0"}, ArgumentTypeError, "dwell"),
    ({"min_peak_speed": "1"}, ArgumentTypeError, "min_peak_speed"),
    ({"segment": 1.5}, ArgumentTypeError, "segment"),
    ({"segment": None}, ArgumentTypeError, "segment"),
    ({"segment": "first"}, InvalidArgumentError, "segment"),
    ({"preprocessing": 5}, ArgumentTypeError, "preprocessing"),
    ({"preprocessing": {"bogus": 1}}, InvalidArgumentError, "preprocessing"),
    ({"preprocessing": {"cutoff": 5.0}}, InvalidArgumentError, "preprocessing"),
    ({"segmentation": {"threshold": 0.1}}, InvalidArgumentError, "segmentation"),
])
def test_wrong_option_types_and_values(movement, options, error, argument):
    with pytest.raises(error) as info:
        rp.fit(*movement, model="minimum_jerk", **options)
    assert type(info.value) is error and info.value.argument == argument
    assert argument in str(info.value)


def test_option_groups_are_frozen_checked_and_picklable():
    options = FitOptions(model="beta_profile", fixed={"a": 2}, bounds={"b": (1, 9)})
    assert options.fixed == {"a": 2.0} and isinstance(options.fixed["a"], float)
    assert options.bounds["b"] == (1.0, 9.0) and options.use_end
    with pytest.raises(Exception):
        options.margin = 1.0
    with pytest.raises(TypeError):
        options.fixed["a"] = 3.0  # read-only view
    for value in (options, PreprocessingOptions(cutoff=None, further={"max_speed": 5.0}),
                  SegmentationOptions(threshold=0.1, further={"noise_ratio": 10.0})):
        assert pickle.loads(pickle.dumps(value)) == value
    assert PreprocessingOptions().keywords()["cutoff"] == 10.0
    assert not FitOptions(model="beta_profile", fixed={"duration": 0.5}).use_end


# ------------------------------------------------------------------------------ fit_segment
def test_fit_segment_checks_its_arguments(movement):
    kinematics, segments = rp.find_movements(*movement)
    segment = [s for s in segments if s.accepted][0]
    with pytest.raises(ArgumentTypeError, match="kinematics must be a reachplan.Kinematics"):
        rp.fit_segment({"time": 1}, segment)
    with pytest.raises(ArgumentTypeError, match="segment must be a reachplan.Segment"):
        rp.fit_segment(kinematics, 0)
    with pytest.raises(ArgumentTypeError, match="neighbours"):
        rp.fit_segment(kinematics, segment, neighbours=[1, 2])
    with pytest.raises(ArgumentTypeError, match="filter_order"):
        rp.fit_segment(kinematics, segment, filter_order=2.5)
    with pytest.raises(ArgumentTypeError, match="scalar"):
        rp.fit_segment(kinematics, segment, scalar="yes")
    with pytest.raises(InvalidArgumentError, match=r"fixed\['duration'\]"):
        rp.fit_segment(kinematics, segment, fixed={"duration": -1.0})
    with pytest.raises(TypeError):
        rp.fit_segment(kinematics, segment, force_bounded=True)  # no test hooks
    assert rp.fit_segment(kinematics, segment, model="beta_profile").converged


# ------------------------------------------------------------------------------ batch
def test_fit_batch_checks_execution_options(movement):
    movements = [movement]
    with pytest.raises(ArgumentTypeError, match="workers must be an integer, got 2.5"):
        rp.fit_batch(movements, workers=2.5, progress=False)
    with pytest.raises(ArgumentTypeError, match="workers"):
        rp.fit_batch(movements, workers="2", progress=False)
    with pytest.raises(InvalidArgumentError, match="workers must be an integer >= 1"):
        rp.fit_batch(movements, workers=0, progress=False)
    with pytest.raises(ArgumentTypeError, match="executor must be a concurrent.futures.Executor"):
        rp.fit_batch(movements, executor=5, progress=False)
    with pytest.raises(ArgumentTypeError, match="chunk_size"):
        rp.fit_batch(movements, chunk_size=1.5, progress=False)
    with pytest.raises(InvalidArgumentError, match="chunk_size"):
        rp.fit_batch(movements, chunk_size=0, progress=False)
    with pytest.raises(ArgumentTypeError, match="progress"):
        rp.fit_batch(movements, progress="no")
    with pytest.raises(ArgumentTypeError, match="unknown option 'bogus'"):
        rp.fit_batch(movements, progress=False, bogus=1)
    with pytest.raises(ArgumentTypeError, match="unknown option 'movement'"):
        rp.fit_batch(movements, progress=False, movement="x")
    # a bad fit option is one error up front, not a failure per movement
    with pytest.raises(InvalidArgumentError, match=r"fixed\['duration'\]"):
        rp.fit_batch(movements * 3, fixed={"duration": 0.0}, progress=False)
    with pytest.raises(ArgumentTypeError, match="filter_model"):
        rp.fit_batch(movements, filter_model="no", progress=False)


def test_fit_batch_and_compare_on_odd_movements(movement):
    assert rp.fit_batch([], progress=False) == []
    with pytest.raises(ArgumentTypeError, match="movements must be an iterable"):
        rp.fit_batch(5, progress=False)
    with pytest.raises(ArgumentTypeError, match="movements must be an iterable"):
        rp.fit_batch("trial.csv", progress=False)
    with pytest.raises(ArgumentTypeError, match=r"movements\[1\] must be a Recording"):
        rp.fit_batch([movement, 5], progress=False)
    with pytest.raises(InvalidArgumentError, match="at least one movement"):
        rp.compare([])
    with pytest.raises(InvalidArgumentError, match="models must name at least one model"):
        rp.compare(*movement, models=[])
    with pytest.raises(ArgumentTypeError, match="models must be a model name"):
        rp.compare(*movement, models=5)
    with pytest.raises(ArgumentTypeError, match="model must be a model name"):
        rp.compare(*movement, models=[5])
    with pytest.raises(ArgumentTypeError, match="executor"):
        rp.compare(*movement, executor=object())


def test_summarize_and_results_table_on_odd_input(movement):
    with pytest.raises(ArgumentTypeError, match="table must be the pandas DataFrame"):
        rp.summarize(5)
    with pytest.raises(InvalidArgumentError, match="without 'model'"):
        rp.summarize(pd.DataFrame())
    empty = rp.summarize(pd.DataFrame({"model": [], "status": []}))
    assert len(empty) == 0 and "fitted" in empty.columns
    with pytest.raises(ArgumentTypeError, match=r"results\[0\] must be a FitResult"):
        rp.fitting.results_table([5])
    with pytest.raises(ArgumentTypeError, match="results must be a sequence"):
        rp.fitting.results_table(5)
    table = rp.fitting.results_table([])
    assert len(table) == 0 and list(table.columns) == ["movement", "model", "status", "reason"]


def test_fit_result_methods_on_odd_input(result):
    with pytest.raises(ArgumentTypeError, match="unknown field 'bogus'"):
        result.replace(bogus=1)
    with pytest.raises(ArgumentTypeError, match="unknown field '_trajectory'"):
        result.replace(_trajectory=None)
    assert result.replace(movement="trial 7").movement == "trial 7"
    with pytest.raises(ArgumentTypeError, match="figure must be a matplotlib Figure"):
        result.plot(figure=5)
    failure = rp.FitFailure("m", "beta_profile", "no movement")
    assert "FAILED" in failure.report() and not failure.ok


def test_no_builtin_exception_escapes_the_public_entries(movement):
    # odd input to every public entry of the fitting package gives a ReachplanError
    t, x = movement
    calls = [
        lambda: rp.fit(t, x, fixed={"a": []}, model="beta_profile"),
        lambda: rp.fit(t, x, bounds={"a": None}, model="beta_profile"),
        lambda: rp.fit(t, x, initial=3),
        lambda: rp.fit(t, x, bounds=[1, 2]),
        lambda: rp.fit([], []),
        lambda: rp.fit(t, "x"),
        lambda: rp.fit(t, x[:5]),
        lambda: rp.fit_segment(None, None),
        lambda: rp.fit_batch(None),
        lambda: rp.fit_batch([{"time": t}], progress=False),
        lambda: rp.compare(None),
        lambda: rp.compare([{"positions": x}], progress=False),
        lambda: rp.summarize(None),
        lambda: rp.summarize(pd.DataFrame({"status": ["ok"]})),
        lambda: rp.fitting.results_table(None),
    ]
    for call in calls:
        with pytest.raises(ReachplanError):
            call()


# ------------------------------------------------------------------------------ properties
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(derandomize=True, deadline=None, max_examples=200)
@given(duration=_ANY_FLOAT, a=_ANY_FLOAT, weight=_ANY_FLOAT, order=st.integers(-5, 40))
def test_fixed_values_are_accepted_exactly_inside_their_domains(duration, a, weight, order):
    # the documented domains: duration > 0 and finite, a >= 1, normalized_weight >= 0 (all
    # finite), minimum-time order an integer from 1 to reachplan.minimum_time.MAX_ORDER (30)
    def accepted(**options):
        try:
            FitOptions(**options)
        except InvalidArgumentError:
            return False
        return True

    assert accepted(model="minimum_jerk", fixed={"duration": duration}) == \
        (math.isfinite(duration) and duration > 0)
    assert accepted(model="beta_profile", fixed={"a": a}) == (math.isfinite(a) and a >= 1)
    assert accepted(model="weighted", fixed={"normalized_weight": weight}) == \
        (math.isfinite(weight) and weight >= 0)
    assert accepted(model="minimum_time", fixed={"order": order}) == (1 <= order <= 30)


@settings(derandomize=True, deadline=None, max_examples=200)
@given(low=_ANY_FLOAT, high=_ANY_FLOAT)
def test_bounds_are_accepted_exactly_when_ordered_inside_the_domain(low, high):
    # bounds of b: low < high inside [1, inf]; of start_time: low < high, any reals
    def accepted(name):
        try:
            FitOptions(model="beta_profile", bounds={name: (low, high)})
        except InvalidArgumentError:
            return False
        return True

    ordered = not (math.isnan(low) or math.isnan(high)) and low < high
    assert accepted("b") == (ordered and low >= 1)
    assert accepted("start_time") == ordered
