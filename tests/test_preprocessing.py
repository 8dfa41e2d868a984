"""Preprocessing: resampling, gaps, jumps, zero-phase Butterworth, differentiation, bad input.

Independent references: the exact magnitude response of a bilinear-transform Butterworth
filter, ``|H|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2 n))``, squared by the forward-
backward pass; the exact gain of the central difference on a sine, ``sin(w dt) / (w dt)``;
linear and cubic signals whose interpolants and derivatives are exact.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachplan as rp
from reachplan.exceptions import DataError, InvalidArgumentError, TooLargeError


def fitted_amplitude_and_phase(t, y, frequency):
    """Least-squares amplitude and phase of y = a sin(wt) + b cos(wt) + c."""
    w = 2 * math.pi * frequency
    design = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (a, b, _), *_ = np.linalg.lstsq(design, y, rcond=None)
    return math.hypot(a, b), math.atan2(b, a)


def butterworth_filtfilt_gain(f, fc, fs, order):
    ratio = math.tan(math.pi * f / fs) / math.tan(math.pi * fc / fs)
    return 1.0 / (1.0 + ratio ** (2 * order))


@pytest.mark.parametrize("order", [2, 4])
@pytest.mark.parametrize("frequency", [0.5, 2.0, 5.0, 10.0, 15.0, 40.0])
def test_zero_phase_butterworth_gain_and_phase(frequency, order):
    fs, fc = 500.0, 10.0
    t = np.arange(0, 12.0, 1 / fs)
    x = 0.01 * np.sin(2 * math.pi * frequency * t)
    kin = rp.preprocess(t, x, cutoff=fc, filter_order=order, max_speed=None, jump_ratio=None)
    middle = slice(t.size // 4, 3 * t.size // 4)  # away from the edges
    amplitude, phase = fitted_amplitude_and_phase(t[middle], kin.positions[middle, 0], frequency)
    expected = butterworth_filtfilt_gain(frequency, fc, fs, order)
    assert amplitude / 0.01 == pytest.approx(expected, abs=2e-4)
    if expected > 1e-3:
        assert abs(phase) < 1e-3  # zero phase
    if frequency == fc:
        assert amplitude / 0.01 == pytest.approx(0.5, abs=2e-4)  # -6 dB at the cutoff


def test_no_filter_leaves_uniform_samples_untouched():
    t = np.arange(100) / 100.0
    rng = np.random.default_rng(3)
    x = rng.normal(size=(100, 2))
    kin = rp.preprocess(t, x, cutoff=None, max_speed=None, jump_ratio=None)
    assert np.array_equal(kin.positions, x) and np.array_equal(kin.unfiltered, x)
    assert kin.rate == pytest.approx(100.0) and kin.cutoff is None
    np.testing.assert_array_equal(kin.time, t[0] + np.arange(100) / kin.rate)


@settings(derandomize=True, deadline=None, max_examples=40)
@given(
    seed=st.integers(0, 2**31),
    step=st.floats(0.002, 0.02),
    jitter=st.floats(0.0, 0.6),
    method=st.sampled_from(["pchip", "linear", "cubic"]),
    slope=st.floats(-1.0, 1.0),
)
def test_resampling_and_filtering_are_exact_on_linear_signals(seed, step, jitter, method, slope):
    rng = np.random.default_rng(seed)
    t = 1.0 + np.cumsum(step * (1 + jitter * rng.uniform(-1, 1, 120)))
    x = np.column_stack([0.2 + slope * t, -0.1 + 0.5 * slope * t])
    rate = 1.0 / (0.7 * step)
    kin = rp.preprocess(t, x, rate=rate, cutoff=min(10.0, rate / 4), max_gap=1.0,
                        interpolation=method)
    grid = kin.time
    exact = np.column_stack([0.2 + slope * grid, -0.1 + 0.5 * slope * grid])
    np.testing.assert_allclose(kin.unfiltered, exact, rtol=0, atol=1e-12)
    np.testing.assert_allclose(kin.positions, exact, rtol=0, atol=1e-6 * max(abs(slope), 1e-3))
    np.testing.assert_allclose(kin.velocity, np.broadcast_to([slope, 0.5 * slope], exact.shape),
                               rtol=0, atol=1e-4 * max(abs(slope), 1e-3))
    np.testing.assert_allclose(np.diff(grid), 1 / rate, rtol=1e-9)


def test_central_difference_gain_on_a_sine():
    fs, f = 85.0, 2.0
    dt, w = 1 / fs, 2 * math.pi * f
    t = np.arange(200) * dt
    kin = rp.preprocess(t, 0.1 * np.sin(w * t), cutoff=None)
    exact = 0.1 * np.cos(w * t) * math.sin(w * dt) / dt  # (x(t+dt) - x(t-dt)) / (2 dt)
    np.testing.assert_allclose(kin.velocity[1:-1, 0], exact[1:-1], rtol=0, atol=1e-12)
    assert kin.differentiation == "central"


def test_savgol_derivative_is_exact_on_a_cubic():
    t = np.arange(150) / 250.0
    x = 0.3 * t**3 - 0.2 * t**2 + 0.05 * t
    kin = rp.preprocess(t, x, cutoff=None, differentiation="savgol", savgol_window=0.05)
    np.testing.assert_allclose(kin.velocity[:, 0], 0.9 * t**2 - 0.4 * t + 0.05, atol=1e-12)


def test_short_gaps_are_interpolated_long_gaps_refused():
    t = np.arange(300) / 100.0
    x = np.column_stack([0.1 * t, 0.05 * t])
    x[50:53] = np.nan  # 40 ms between valid samples: filled
    x[100:120] = np.nan  # 210 ms: refused
    x[:2] = np.nan  # edge
    kin = rp.preprocess(t, x, cutoff=None, max_gap=0.05)
    gaps = {(round(g.start, 3), round(g.end, 3)): g for g in kin.gaps}
    assert gaps[(0.49, 0.53)].filled and not gaps[(0.49, 0.53)].edge
    assert not gaps[(0.99, 1.2)].filled and gaps[(0.99, 1.2)].duration == pytest.approx(0.21)
    assert gaps[(0.0, 0.02)].edge
    assert kin.refused_gaps == (gaps[(0.99, 1.2)],)
    np.testing.assert_allclose(kin.positions[50:53], np.column_stack([0.1 * t, 0.05 * t])[50:53],
                               atol=1e-15)
    assert np.isnan(kin.positions[100:120]).all() and np.isnan(kin.speed[100:120]).all()
    assert np.isfinite(kin.speed[121:]).all() and np.isfinite(kin.speed[2:99]).all()
    assert np.isnan(kin.positions[:2]).all()
    assert kin.missing_samples == 25


def test_filter_runs_separately_around_a_refused_gap():
    t = np.arange(400) / 200.0
    x = np.where(t < 1.0, 0.0, 0.2)  # a step hidden inside a refused gap
    x = x.astype(float)
    x[180:220] = np.nan
    kin = rp.preprocess(t, x, cutoff=10.0, max_gap=0.05, max_speed=None)
    np.testing.assert_allclose(kin.positions[:180, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(kin.positions[220:, 0], 0.2, atol=1e-12)


def test_stale_first_frame_and_spikes_are_masked():
    t = np.arange(200) / 85.0
    reach = rp.minimum_jerk([0.0, 0.0], [0.3, 0.1], 0.6, start_time=0.8)
    x = reach(t)
    x[0] = x[1] + [0.04, 0.0]  # the stale first frame: 40 mm away
    x[120] = x[120] + [0.0, 0.2]  # a spike: 0.2 m in one frame = 17 m/s
    kin = rp.preprocess(t, x, cutoff=None, interpolation="linear")
    assert kin.jumps == (0, 120)
    assert np.isnan(kin.positions[0]).all()
    np.testing.assert_allclose(kin.unfiltered[120], (x[119] + x[121]) / 2, atol=1e-12)
    clean = rp.preprocess(t[1:], np.delete(x, 0, axis=0), jump_ratio=None, max_speed=None)
    assert clean.jumps == ()


@settings(derandomize=True, deadline=None, max_examples=40)
@given(
    seed=st.integers(0, 2**31),
    duration=st.floats(0.15, 2.0),
    amplitude=st.floats(0.01, 0.8),
    rate=st.sampled_from([60.0, 85.0, 120.0, 250.0, 500.0]),
    late=st.floats(-0.3, 0.5),
)
def test_jump_detector_leaves_real_movements_alone(seed, duration, amplitude, rate, late):
    """A minimum-jerk reach with noise, possibly already moving when the recording starts."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(rate * (duration + 1.0))) / rate
    reach = rp.minimum_jerk(0.0, amplitude, duration, start_time=late)
    x = reach(t) + rng.normal(0, 5e-5, t.size)
    assert rp.preprocess(t, x, cutoff=min(10.0, rate / 3)).jumps == ()


def test_recording_can_be_passed_directly():
    t = np.arange(100) / 100.0
    rec = rp.recording_from_arrays(t, np.column_stack([t, t]))
    kin = rp.preprocess(rec, cutoff=None)
    np.testing.assert_allclose(kin.speed, math.sqrt(2), rtol=1e-12)


def test_irregular_times_to_a_given_rate():
    rng = np.random.default_rng(5)
    t = np.cumsum(rng.choice([0.0118, 0.0118, 0.0118, 0.0236], 300))
    x = np.sin(2 * t)
    cubic = rp.preprocess(t, x, rate=100.0, cutoff=None, max_gap=0.05, interpolation="cubic")
    assert cubic.rate == 100.0 and cubic.time[0] == t[0]
    np.testing.assert_allclose(cubic.positions[:, 0], np.sin(2 * cubic.time), atol=2e-6)
    # PCHIP's slopes are first-order: O(h^3) error, 1e-4 here, a sub-0.1-mm error for a reach
    pchip = rp.preprocess(t, x, rate=100.0, cutoff=None, max_gap=0.05)
    np.testing.assert_allclose(pchip.positions[:, 0], np.sin(2 * pchip.time), atol=2e-4)


@pytest.mark.parametrize(
    "time, positions, options, message",
    [
        ([], [], {}, "empty"),
        ([0, 1, 2], [[0, 0], [1, 1]], {}, r"positions must have shape \(N,\) or \(N, dims\)"),
        ([0, 0.1, 0.1, 0.2, 0.3], [0, 1, 2, 3, 4], {}, "strictly increasing.*samples 1 and 2"),
        ([0, 0.2, 0.1, 0.3, 0.4], [0, 1, 2, 3, 4], {}, "strictly increasing"),
        ([0, 0.1, 0.2, 0.3], [np.nan] * 4, {}, "all 4 samples are missing"),
        ([0, 0.1, 0.2, 0.3, 0.4], [0, np.nan, 1, np.nan, 2], {}, "too few valid samples: 3 < 4"),
        ([0, 0.01, 0.02, 0.03, 0.04], [0, 1, 2, 3, np.inf], {}, "inf at sample 4"),
        ([0, np.nan, 0.02, 0.03], [0, 1, 2, 3], {}, "time must be finite"),
        (np.arange(50) / 30, np.zeros(50), {"cutoff": 20.0}, "below the Nyquist frequency"),
        ([[0, 1]], [0, 1], {}, r"time must be 1-D"),
    ],
)
def test_bad_input_is_a_clear_data_error(time, positions, options, message):
    with pytest.raises(DataError, match=message):
        rp.preprocess(time, positions, **options)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"differentiation": "spline"}, "differentiation must be"),
        ({"interpolation": "nearest"}, "interpolation must be"),
        ({"filter_order": 0}, "filter_order must be an integer from 1 to 8"),
        ({"max_gap": -1.0}, "max_gap must be positive"),
        ({"cutoff": 0.0}, "cutoff must be positive"),
        ({"rate": float("nan")}, "rate must be positive"),
    ],
)
def test_bad_options_name_the_argument(options, message):
    t = np.arange(50) / 100.0
    with pytest.raises(InvalidArgumentError, match=message):
        rp.preprocess(t, t, **options)


def test_kinematics_is_immutable():
    t = np.arange(50) / 100.0
    kin = rp.preprocess(t, t)
    with pytest.raises(ValueError):
        kin.speed[0] = 1.0
    with pytest.raises(Exception):
        kin.rate = 3.0


def test_errors_on_a_recording_name_it():
    rec = rp.recording_from_arrays([0.0, 0.01, 0.02], np.zeros((3, 2)), trial=17,
                                   source="rtgData.txt")
    with pytest.raises(DataError, match=r"^rtgData.txt \(trial 17\): positions: too few valid samples: 3 < 4"):
        rp.preprocess(rec)
    with pytest.raises(DataError, match=r"^rtgData.txt \(trial 17\): positions: too few"):
        rp.find_movements(rec)


# --------------------------------------------------------------------------------------------
# sizes beyond the documented limit, wrong types, options checked without data


def test_a_huge_rate_is_refused_before_allocating():
    t = np.arange(50) / 100.0
    with pytest.raises(TooLargeError, match=r"must hold at most 2,000,000 samples, got "
                                               r"4\.9e\+11 \(rate 1e\+12 Hz over 0\.49 s") as info:
        rp.preprocess(t, t, rate=1e12, cutoff=None)
    assert info.value.argument == "rate" and isinstance(info.value, InvalidArgumentError)


def test_one_corrupt_time_stamp_is_refused_not_resampled():
    t = np.arange(200) / 100.0
    x = np.column_stack([t, t, t])
    corrupt = t.copy()
    corrupt[-1] = 1e9   # a corrupt stamp, still increasing: a 1e9 s span at 100 Hz
    with pytest.raises(TooLargeError, match=r"time: .* at most 2,000,000 samples, got "
                                               r"1e\+11 .*corrupt") as info:
        rp.preprocess(corrupt, x)
    assert info.value.argument == "time"


def test_the_limit_is_inclusive():
    from reachplan.preprocessing import MAX_RESAMPLED_SAMPLES

    assert MAX_RESAMPLED_SAMPLES == 2_000_000
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    rate = (MAX_RESAMPLED_SAMPLES - 1) / 4.0    # exactly the limit: t0 + k / rate, k < limit
    kinematics = rp.preprocess(t, t, rate=rate, cutoff=None, max_gap=2.0)
    assert kinematics.time.size == MAX_RESAMPLED_SAMPLES
    with pytest.raises(TooLargeError):
        rp.preprocess(t, t, rate=rate * (1 + 1e-6), cutoff=None, max_gap=2.0)


@pytest.mark.parametrize("time, positions, options, message", [
    (["0", "0.1", "0.2", "0.3", "0.4"], [0, 1, 2, 3, 4], {}, "time must hold real numbers"),
    ("abc", [0, 1], {}, "time must be an array of real numbers"),
    (None, None, {}, "time must be an array of real numbers"),
    (np.arange(5) / 10, [True, False, True, True, False], {}, "positions must hold real"),
    (np.arange(5) / 10, [[0, None]] * 5, {}, "positions must hold real"),
    (np.arange(5) / 10, np.arange(5.0), {"rate": "100"}, "rate must be a real number"),
    (np.arange(5) / 10, np.arange(5.0), {"cutoff": True}, "cutoff must be a real number"),
    (np.arange(5) / 10, np.arange(5.0), {"filter_order": 2.0}, "filter_order must be an int"),
    (np.arange(5) / 10, np.arange(5.0), {"differentiation": 1}, "differentiation must be"),
    (np.arange(5) / 10, np.arange(5.0), {"max_speed": "fast"}, "max_speed must be a real"),
])
def test_wrong_types_are_argument_type_errors(time, positions, options, message):
    with pytest.raises(rp.ArgumentTypeError, match=message):
        rp.preprocess(time, positions, **options)


@pytest.mark.parametrize("options, message", [
    ({"cutoff": -5.0}, "cutoff must be positive and finite or None, got -5.0"),
    ({"rate": 100.0, "cutoff": 50.0}, "below the Nyquist frequency rate / 2 = 50 Hz"),
    ({"min_jump_speed": -1.0}, "min_jump_speed must be >= 0"),
    ({"filter_order": 9}, "filter_order must be an integer from 1 to 8, got 9"),
    ({"interpolation": "nearest"}, "interpolation must be one of 'pchip'"),
])
def test_check_options_needs_no_data(options, message):
    with pytest.raises(InvalidArgumentError, match=message):
        rp.preprocessing.check_options(**options)


def test_check_options_returns_the_canonical_defaults():
    checked = rp.preprocessing.check_options(filter_order=np.int64(3), cutoff=12)
    assert checked == dict(rp.preprocessing.DEFAULTS, rate=None, cutoff=12.0, filter_order=3)
    assert type(checked["filter_order"]) is int and type(checked["cutoff"]) is float


def test_a_cutoff_above_the_data_nyquist_is_a_data_error():
    t = np.arange(50) / 30.0   # 30 Hz data: the default 10 Hz cutoff is fine, 20 Hz is not
    with pytest.raises(DataError, match="Nyquist frequency of the data rate / 2 = 15 Hz"):
        rp.preprocess(t, t, cutoff=20.0)
