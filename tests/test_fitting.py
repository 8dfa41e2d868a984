"""Fitting: synthetic round trips, parameter handling, bad input, compare, pickling.

Truth comes from the generating model (planned with reachplan's planning functions, whose own
correctness is tested elsewhere) plus seeded noise; the fit must recover it within its
reported standard errors. The weighted adapter is checked against the closed form of eq. 30
typed in here independently.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import reachplan as rp
from reachplan.exceptions import DataError, InvalidArgumentError, ReachplanError
from reachplan.fitting.models import MODELS, Weighted
from reachplan.fitting.synthetic import synthetic_recording

needs_weighted = pytest.mark.skipif(not hasattr(rp, "weighted"),
                                    reason="reachplan.weighted (branch boundary) not merged")
needs_minimum_time = pytest.mark.skipif(not hasattr(rp, "minimum_time"),
                                        reason="reachplan.minimum_time (branch mintime) not merged")


def _random_movement(rng, model):
    amplitude = rng.uniform(0.1, 0.4)
    duration = rng.uniform(0.3, 0.9)
    direction = rng.normal(size=3)
    start = rng.normal(0.0, 0.1, 3)
    end = start + amplitude * direction / np.linalg.norm(direction)
    start_time = rng.uniform(0.5, 1.0)
    truth = {"start_time": start_time, "duration": duration, "amplitude": amplitude}
    if model == "minimum_jerk":
        trajectory = rp.minimum_jerk(start, end, duration, start_time=start_time)
    elif model == "minimum_effort":
        truth["order"] = rng.uniform(2.5, 5.0)
        trajectory = rp.minimum_effort(start, end, duration, order=truth["order"],
                                       start_time=start_time)
    elif model == "beta_profile":
        truth["a"], truth["b"] = rng.uniform(1.5, 4.0), rng.uniform(2.0, 6.0)
        trajectory = rp.beta_profile(start, end, duration, a=truth["a"], b=truth["b"],
                                     start_time=start_time)
    elif model == "weighted":
        truth["normalized_weight"] = rng.uniform(0.5, 30.0)
        soft = rp.weighted(0.0, normalized_weight=truth["normalized_weight"])
        trajectory = rp.minimum_effort(start, end, duration, order=3, initial=[0.0, soft],
                                       final=[0.0, soft], start_time=start_time)
    else:
        truth["order"] = int(rng.integers(2, 6))
        trajectory = rp.minimum_time(start, end, order=truth["order"], duration=duration,
                                     start_time=start_time)
    return trajectory, truth, (start, end)


def _round_trip(model, cases=40, seed=11):
    rng = np.random.default_rng(seed)
    z, relative = [], []
    for _ in range(cases):
        trajectory, truth, (start, end) = _random_movement(rng, model)
        rate = float(rng.choice([100.0, 200.0, 250.0]))
        t, x = synthetic_recording(trajectory, rate=rate, noise=0.0002, rng=rng)
        result = rp.fit(t, x, model=model)
        assert result.converged
        continuous = {k: v for k, v in truth.items() if not (model == "minimum_time" and k == "order")}
        z.append([(result.params[k] - v) / result.stderr[k] for k, v in continuous.items()])
        relative.append([abs(result.params[k] - v) / v for k, v in continuous.items()])
        # positions: straight-line fit of the recorded positions
        assert np.allclose(result.params["start"], start, atol=2e-3)
        assert np.allclose(result.params["end"], end, atol=2e-3)
        if model == "minimum_time":
            assert result.params["order"] == truth["order"]
    return list(continuous), np.abs(np.array(z)), np.array(relative)


@pytest.mark.parametrize("model", ["minimum_jerk", "minimum_effort", "beta_profile",
                                   pytest.param("weighted", marks=needs_weighted),
                                   pytest.param("minimum_time", marks=needs_minimum_time)])
def test_synthetic_round_trip_within_standard_errors(model):
    names, z, relative = _round_trip(model, cases=40 if model != "minimum_time" else 12)
    coverage = (z < 2.0).mean(axis=0)
    # nominal 95 %; the noise-model standard errors are slightly conservative
    assert np.all(coverage >= 0.85), dict(zip(names, coverage))
    # the errors are not vacuous: typical |z| is of order one, not tiny
    assert np.all(np.median(z, axis=0) > 0.15), dict(zip(names, np.median(z, axis=0)))
    # absolute sanity (worst case): onset and amplitude within 3 %, duration within 6 %
    # (correlated with the order for flat-tailed high orders), shape parameters within 20 %
    for i, name in enumerate(names):
        limit = {"start_time": 0.03, "amplitude": 0.03, "duration": 0.06}.get(name, 0.2)
        if model == "weighted":
            # large weights are barely distinguishable from minimum jerk (-> infinity): the
            # weight, and through it the timing, is weakly determined in slow reaches
            if name == "normalized_weight":  # may run off to its bound: check the median
                assert np.median(relative[:, i]) < 0.3
                continue
            limit = 3 * limit
        assert np.max(relative[:, i]) < limit, (name, np.max(relative[:, i]))


def test_filter_bias_is_removed_by_filtering_the_model():
    # A 10 Hz filter makes Beta(2, 4) look like Beta(2.3, 4.9) (measured with the plain fit);
    # filtering the model like the data recovers the truth to < 1 % on noise-free data.
    trajectory = rp.beta_profile([0, 0, 0], [0.2, 0.1, 0.05], 0.5, a=2.0, b=4.0, start_time=0.5)
    t, x = synthetic_recording(trajectory, rate=250.0, noise=0.0)
    plain = rp.fit(t, x, model="beta_profile", filter_model=False)
    filtered = rp.fit(t, x, model="beta_profile")
    assert plain.params["b"] > 4.4
    assert abs(filtered.params["a"] - 2.0) < 0.01 and abs(filtered.params["b"] - 4.0) < 0.02
    assert abs(filtered.params["duration"] - 0.5) < 0.002


# ------------------------------------------------------------------------------ adapters
def _eq30(s, w):
    """Paper eq. 30, typed in from the paper: x = tau^2 (30 + 10 w tau - 15 (2 + w) tau^2
    + 6 (2 + w) tau^3) / (12 + w)."""
    return s ** 2 * (30 + 10 * w * s - 15 * (2 + w) * s ** 2 + 6 * (2 + w) * s ** 3) / (12 + w)


@pytest.mark.parametrize("w", [0.0, 0.7, 5.0, 60.0])
def test_weighted_adapter_matches_equation_30(w):
    s = np.linspace(0.0, 1.0, 101)
    p, p1, p2, dw = Weighted.normalized(s, w)
    assert np.allclose(p, _eq30(s, w), atol=1e-14)
    h = 1e-6
    assert np.allclose(p1, (_eq30(s + h, w) - _eq30(s - h, w)) / (2 * h), atol=1e-7)
    d1 = lambda ww: (_eq30(s + h, ww) - _eq30(s - h, ww)) / (2 * h)  # noqa: E731
    assert np.allclose(dw, (d1(w + 1e-4) - d1(w - 1e-4)) / 2e-4, atol=1e-5)
    # boundary values of eq. 30: at rest at both ends, acceleration 60/(w + 12) at s = 0
    assert abs(p2[0] - 60.0 / (w + 12.0)) < 1e-12 and abs(p1[-1]) < 1e-12


@needs_weighted
def test_weighted_adapter_trajectory_is_equation_30():
    w = 4.0
    trajectory = MODELS["weighted"].trajectory(0.0, 1.0, 1.0, 0.0, {"normalized_weight": w})
    s = np.linspace(0.0, 1.0, 41)
    assert np.allclose(trajectory(s), _eq30(s, w), atol=1e-12)


@pytest.mark.parametrize("name", ["minimum_jerk", "minimum_effort", "beta_profile",
                                  pytest.param("weighted", marks=needs_weighted),
                                  pytest.param("minimum_time", marks=needs_minimum_time)])
def test_speed_jacobian_matches_finite_differences(name):
    from reachplan.fitting.model_filter import ModelFilter

    model = MODELS[name]
    shape = {"minimum_jerk": {}, "minimum_effort": {"order": 3.7}, "beta_profile": {"a": 2.2, "b": 3.9},
             "weighted": {"normalized_weight": 3.0}, "minimum_time": {"order": 3}}[name]
    t = np.arange(0.0, 1.2, 1.0 / 200.0)
    params = [0.3123, 0.52, 0.27]  # start not on a sample (the one-sided kink)
    for operator in (None, ModelFilter(200.0, 10.0, 2, True)):
        value, jacobian = model.speed(t, *params, shape, operator)
        continuous = [k for k in model.shape_names if k not in model.discrete]
        vector = params + [shape[k] for k in continuous]
        for column in range(len(vector)):
            h = 1e-6 * max(abs(vector[column]), 1.0)
            shifted = []
            for sign in (1, -1):
                x = list(vector)
                x[column] += sign * h
                sh = dict(shape, **dict(zip(continuous, x[3:])))
                shifted.append(model.speed(t, *x[:3], sh, operator)[0])
            numeric = (shifted[0] - shifted[1]) / (2 * h)
            # the bang-bang profile has kinks: compare away from them
            mask = np.abs(numeric - jacobian[:, column]) < 1e3 if name == "minimum_time" else slice(None)
            scale = np.max(np.abs(numeric)) + 1e-12
            error = np.abs(numeric - jacobian[:, column])[mask]
            assert np.quantile(error, 0.95) < 1e-4 * scale, (name, column)


# ------------------------------------------------------------------------------ parameters
@pytest.fixture(scope="module")
def movement():
    trajectory = rp.beta_profile([0.0, 0.0], [0.25, 0.1], 0.55, a=2.2, b=3.6, start_time=0.6)
    return synthetic_recording(trajectory, rate=200.0, noise=0.0002, rng=3)


def test_fixed_parameters_stay_fixed(movement):
    t, x = movement
    result = rp.fit(t, x, model="minimum_effort", fixed={"order": 3.5})
    assert result.params["order"] == 3.5 and result.stderr["order"] == 0.0
    assert "order" not in result.free and result.n_parameters == 3
    result = rp.fit(t, x, model="beta_profile", fixed={"a": 2.0, "duration": 0.6,
                                               "start": [0.0, 0.0]})
    assert result.params["a"] == 2.0 and result.params["duration"] == 0.6
    assert np.array_equal(result.params["start"], [0.0, 0.0])
    assert result.n_parameters == 3  # start_time, amplitude, b


def test_bounds_are_respected_and_reported(movement):
    t, x = movement
    result = rp.fit(t, x, model="beta_profile", bounds={"a": (2.5, 5.0)})
    assert 2.5 <= result.params["a"] <= 5.0
    assert "a" in result.at_bounds
    assert "a = 2.5 is at its bound" in result.report()
    result = rp.fit(t, x, model="beta_profile", bounds={"duration": (0.3, 0.5)})
    assert result.params["duration"] <= 0.5 + 1e-12 and "duration" in result.at_bounds


def test_initial_values_are_used(movement):
    t, x = movement
    result = rp.fit(t, x, model="beta_profile", initial={"a": 3.0, "b": 3.0})
    assert result.initial["a"] == 3.0 and result.initial["b"] == 3.0
    assert abs(result.params["a"] - 2.2) < 0.2


def test_bad_parameter_names_and_models(movement):
    t, x = movement
    with pytest.raises(InvalidArgumentError, match="unknown parameter 'order'"):
        rp.fit(t, x, model="beta_profile", fixed={"order": 3})
    with pytest.raises(InvalidArgumentError, match="model must be one of"):
        rp.fit(t, x, model="lognormal")
    with pytest.raises(InvalidArgumentError, match="low < high"):
        rp.fit(t, x, model="beta_profile", bounds={"a": (3, 2)})
    with pytest.raises(InvalidArgumentError, match="covariance"):
        rp.fit(t, x, model="beta_profile", covariance="bootstrap")


# ------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("case", ["all_nan", "constant", "few", "decreasing", "shape", "empty",
                                  "text"])
def test_bad_input_gives_a_clear_error(case):
    t = np.arange(0.0, 2.0, 0.005)
    x = np.column_stack([np.linspace(0.0, 0.3, t.size), np.zeros(t.size)])
    if case == "all_nan":
        x[:] = np.nan
    elif case == "constant":
        x[:] = 0.1
    elif case == "few":
        t, x = t[:3], x[:3]
    elif case == "decreasing":
        t = t[::-1].copy()
    elif case == "shape":
        x = x[:-5]
    elif case == "empty":
        t, x = t[:0], x[:0]
    elif case == "text":
        x = "positions"
    with pytest.raises(ReachplanError) as info:
        rp.fit(t, x, model="beta_profile")
    assert isinstance(info.value, (DataError, InvalidArgumentError))
    assert "scipy" not in str(info.value)


def test_no_movement_names_the_rejected_segments():
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 2.0, 0.005)
    x = 0.1 + rng.normal(0.0, 0.0002, (t.size, 3))  # noise only
    with pytest.raises(DataError, match="no accepted movement|no movement|rest"):
        rp.fit(t, x, model="minimum_jerk")


def test_singular_jacobian_gives_nan_and_a_diagnostic():
    from reachplan.fitting.covariance import parameter_covariance

    notes = []
    jacobian = np.column_stack([np.ones(50), 2 * np.ones(50), np.arange(50.0)])
    cov = parameter_covariance(jacobian, np.ones(50), "noise", 5, None, ("p", "q", "r"), notes)
    assert np.all(np.isnan(cov)) and "singular" in notes[0]


def test_report_plot_and_summaries(movement):
    import matplotlib

    matplotlib.use("Agg")
    t, x = movement
    result = rp.fit(t, x, model="minimum_jerk")
    text = result.report()
    assert "Vmax*T/L = 1.875" in text and "AIC" in text
    assert result.vmax_t_over_l == 1.875 and result.peak_time_fraction == 0.5
    # a 5 % threshold shortens the movement: Vmax T / L read from the segment is smaller
    assert result.segment_summary["vmax_t_over_l"] < 1.8
    figure = result.plot()
    assert len(figure.axes) == 2
    # AIC and BIC follow their stated formulas
    n, k = result.n_samples, result.n_parameters
    rss = float(result.residuals @ result.residuals)
    assert math.isclose(result.aic, n * math.log(rss / n) + 2 * k)
    assert math.isclose(result.bic, n * math.log(rss / n) + k * math.log(n))
    assert isinstance(result.trajectory, rp.Trajectory)
    with pytest.raises(Exception):
        result.params["duration"] = 1.0
    with pytest.raises(Exception):
        result.rmse_speed = 0.0


# ------------------------------------------------------------------------------ compare
def test_compare_picks_the_generating_model():
    rng = np.random.default_rng(4)
    cases = {
        "minimum_jerk": rp.minimum_jerk([0, 0, 0], [0.2, 0.1, 0.05], 0.5, start_time=0.5),
        "beta_profile": rp.beta_profile([0, 0, 0], [0.2, 0.1, 0.05], 0.5, a=2.0, b=4.5, start_time=0.5),
        "minimum_effort": rp.minimum_effort([0, 0, 0], [0.2, 0.1, 0.05], 0.5, order=5.0,
                                            start_time=0.5),
    }
    movements = {name: synthetic_recording(tr, rate=200.0, noise=0.0001, rng=rng)
                 for name, tr in cases.items()}
    table = rp.compare(list(movements.values()), models=["minimum_jerk", "minimum_effort",
                                                         "beta_profile"], progress=False, workers=1)
    assert len(table) == 9 and set(table["status"]) == {"ok"}
    for index, name in enumerate(movements):
        rows = table[table["movement"] == index]
        assert rows.loc[rows["best_bic"], "model"].item() == name
        assert rows["delta_bic"].min() == 0.0
    summary = rp.summarize(table)
    assert summary.loc["beta_profile", "best_bic"] == 1 and summary.loc["minimum_jerk", "fitted"] == 3


# ------------------------------------------------------------------------------ pickling / batch
def test_trajectory_pickle_round_trip():
    trajectories = [rp.minimum_jerk(0.0, 0.3, 0.5), rp.minimum_effort([0, 0], [1, 2], 0.7, order=3.5),
                    rp.beta_profile(0.0, 1.0, 0.4, a=2.0, b=5.0, start_time=1.0)]
    if hasattr(rp, "weighted"):
        soft = rp.weighted(0.0, normalized_weight=3.0)
        trajectories.append(rp.minimum_effort(0.0, 1.0, 1.0, initial=[0.0, soft], final=[0.0, soft]))
    if hasattr(rp, "minimum_time"):
        trajectories.append(rp.minimum_time(0.0, 0.2, order=3, duration=0.5))
    t = np.linspace(-0.2, 1.6, 37)
    for trajectory in trajectories:
        copy = pickle.loads(pickle.dumps(trajectory))
        assert type(copy) is type(trajectory) and copy.model == trajectory.model
        assert np.array_equal(copy(t), trajectory(t)) and np.array_equal(copy(t, 1), trajectory(t, 1))


def test_fit_result_pickle_round_trip(movement):
    t, x = movement
    result = rp.fit(t, x, model="beta_profile")
    copy = pickle.loads(pickle.dumps(result))
    assert copy.params["a"] == result.params["a"] and copy.aic == result.aic
    assert np.array_equal(copy.params["end"], result.params["end"])
    assert np.array_equal(copy.trajectory(t), result.trajectory(t))


def _batch_movements():
    rng = np.random.default_rng(8)
    out = []
    for _ in range(5):
        trajectory, _, _ = _random_movement(rng, "beta_profile")
        out.append(synthetic_recording(trajectory, rate=200.0, rng=rng))
    t = np.arange(0.0, 1.0, 0.005)
    out.insert(2, (t, np.full((t.size, 3), np.nan)))  # all missing: a failure, not a crash
    return out


def test_fit_batch_reports_failures_per_movement():
    movements = _batch_movements()
    results = rp.fit_batch(movements, model="beta_profile", workers=1, progress=False)
    assert [r.ok for r in results] == [True, True, False, True, True, True]
    assert results[2].movement == 2 and "missing" in results[2].reason.lower()
    serial = [r.params["a"] for r in results if r.ok]
    # the process pool gives the same numbers
    pooled = rp.fit_batch(movements, model="beta_profile", workers=2, progress=False, chunk_size=2)
    assert [r.params["a"] for r in pooled if r.ok] == serial
    table = rp.fitting.results_table(pooled)
    assert list(table["status"]) == ["ok", "ok", "failed", "ok", "ok", "ok"]


def test_fit_batch_on_a_dask_executor():
    distributed = pytest.importorskip("distributed")
    movements = _batch_movements()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        results = rp.fit_batch(movements, model="beta_profile", executor=client.get_executor(),
                               progress=False, chunk_size=2)
    assert [r.ok for r in results] == [True, True, False, True, True, True]
    serial = rp.fit_batch(movements, model="beta_profile", workers=1, progress=False)
    assert [r.params["a"] for r in results if r.ok] == [r.params["a"] for r in serial if r.ok]
