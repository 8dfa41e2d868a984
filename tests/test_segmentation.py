"""Segmentation: onset/offset of known movements, reasons for rejection, bad input, fixtures.

Reference: the minimum-jerk speed is ``16 s^2 (1 - s)^2`` times its peak, so a threshold r
(fraction of the peak) is crossed at ``s = (1 - sqrt(1 - sqrt(r))) / 2``; computed below with
sympy (exact), independently of the code under test.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import reachplan as rp
from reachplan.exceptions import ArgumentTypeError, DataError, InvalidArgumentError

DATA = Path(__file__).parent / "data"


@functools.lru_cache(maxsize=None)
def crossing_fraction(threshold) -> float:
    """Normalised time where 16 s^2 (1-s)^2 = threshold on the rising side (sympy, exact)."""
    s = sp.symbols("s", positive=True)
    roots = sp.solve(sp.Eq(16 * s**2 * (1 - s) ** 2, sp.nsimplify(threshold)), s)
    return float(min(r for r in roots if 0 < r < sp.Rational(1, 2)))


def minimum_jerk_distance(s: float) -> float:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


S05 = crossing_fraction(0.05)


def test_reference_numbers_of_the_5_percent_threshold():
    assert S05 == pytest.approx(0.0594341132560, abs=1e-12)
    duration_fraction = 1 - 2 * S05
    distance_fraction = 1 - 2 * minimum_jerk_distance(S05)
    assert 15 / 8 * duration_fraction / distance_fraction == pytest.approx(1.658479822, abs=1e-9)


def reach_samples(duration, amplitude, rate, *, start_time=0.5, rest=0.5, noise=0.0, seed=0,
                  end=(1.0, 0.4, -0.3)):
    rng = np.random.default_rng(seed)
    t = np.arange(int(rate * (start_time + duration + rest))) / rate
    direction = np.asarray(end) / np.linalg.norm(end)
    reach = rp.minimum_jerk([0.1, 0.2, 0.3], (np.array([0.1, 0.2, 0.3]) + amplitude * direction).tolist(),
                            duration, start_time=start_time)
    return t, reach(t) + rng.normal(0.0, noise, (t.size, 3))


def test_minimum_jerk_onset_offset_and_peak_without_filter():
    T, L, rate = 1.0, 0.25, 1000.0
    t, x = reach_samples(T, L, rate)
    kin, segments = rp.find_movements(t, x, cutoff=None)
    (segment,) = segments
    assert segment.accepted and segment.reason.startswith("accepted: duration 0.881 s")
    assert segment.onset == pytest.approx(0.5 + S05 * T, abs=0.1 / rate)
    assert segment.offset == pytest.approx(0.5 + (1 - S05) * T, abs=0.1 / rate)
    assert segment.peak_speed == pytest.approx(15 / 8 * L / T, rel=1e-5)
    assert segment.peak_time == pytest.approx(1.0, abs=1 / rate)
    assert segment.threshold_speed == pytest.approx(0.05 * segment.peak_speed)
    assert segment.amplitude == pytest.approx(L * (1 - 2 * minimum_jerk_distance(S05)), rel=1e-4)
    assert segment.peak_speed * segment.duration / segment.amplitude == pytest.approx(1.65848, abs=1e-3)
    assert kin.time[segment.onset_index] >= segment.onset > kin.time[segment.onset_index - 1]
    assert kin.time[segment.offset_index] <= segment.offset < kin.time[segment.offset_index + 1]


@settings(derandomize=True, deadline=None, max_examples=30)
@given(
    duration=st.floats(0.4, 1.5),
    amplitude=st.floats(0.1, 0.5),
    rate=st.sampled_from([100.0, 200.0, 250.0, 500.0]),
    threshold=st.sampled_from([0.02, 0.05, 0.1]),
    seed=st.integers(0, 2**31),
)
def test_onset_and_offset_within_two_samples_with_noise_and_filter(duration, amplitude, rate,
                                                                     threshold, seed):
    t, x = reach_samples(duration, amplitude, rate, noise=1e-5, seed=seed)  # Optotrak-like
    _, segments = rp.find_movements(t, x, threshold=threshold)
    accepted = [s for s in segments if s.accepted]
    assert len(accepted) == 1, [s.reason for s in segments]
    s = crossing_fraction(threshold)
    # The 10 Hz filter spreads short movements (docs/data.md, "What the filter cutoff does"):
    # over this range the error reaches 2.24 samples (4.5 ms) at T = 0.4 s, 500 Hz, 2 %, and
    # 5.4 ms at 100 Hz; the documented contract is 2.5 samples and 6 ms.
    for measured, expected in ((accepted[0].onset, 0.5 + s * duration),
                               (accepted[0].offset, 0.5 + (1 - s) * duration)):
        assert abs(measured - expected) <= min(2.5 / rate, 6e-3)


def test_several_movements_and_dwell_merging():
    rate = 250.0
    t = np.arange(int(rate * 3.0)) / rate
    out = rp.minimum_jerk(0.0, 0.2, 0.5, start_time=0.3)
    back = rp.minimum_jerk(0.2, 0.05, 0.6, start_time=1.5)
    x = np.where(t < 1.2, out(t), back(t))
    _, segments = rp.find_movements(t, x, cutoff=None)
    assert [s.accepted for s in segments] == [True, True]
    assert segments[0].onset == pytest.approx(0.3 + S05 * 0.5, abs=1 / rate)
    # the threshold is 5 % of the recording's peak (the first movement's, 0.75 m/s), i.e. 8 %
    # of the second movement's own peak (0.46875 m/s)
    relative = 0.05 * (0.2 / 0.5) / (0.15 / 0.6)
    s2 = crossing_fraction(relative)
    assert segments[1].onset == pytest.approx(1.5 + s2 * 0.6, abs=1 / rate)
    assert segments[1].amplitude == pytest.approx(0.15 * (1 - 2 * minimum_jerk_distance(s2)), rel=1e-3)
    # the rest between them lasts 0.79 s (0.77 to 1.56 s): a dwell of 1 s merges the two
    rest = segments[1].onset - segments[0].offset
    assert 0.75 < rest < 0.85
    _, merged = rp.find_movements(t, x, cutoff=None, dwell=1.0)
    assert len(merged) == 1 and merged[0].accepted is False  # and then lacks dwell before onset
    assert merged[0].reason == "less than dwell 1 s below threshold before onset (0.33 s)"
    _, dwelled = rp.find_movements(t, x, cutoff=None, dwell=0.2)
    assert [s.accepted for s in dwelled] == [True, True]


def test_rejection_reasons():
    rate = 250.0
    t = np.arange(int(rate * 2.0)) / rate
    main = rp.minimum_jerk(0.0, 0.3, 0.5, start_time=0.3)
    blip = rp.minimum_jerk(0.0, 0.004, 0.05, start_time=1.4)
    x = main(t) + blip(t)
    _, segments = rp.find_movements(t, x, cutoff=None)
    assert segments[0].accepted
    # the threshold is 5 % of the main peak, 37 % of the blip's: it is cut to ~0.03 s
    assert segments[1].reason.startswith("too short: 0.03") and "< min_duration 0.1 s" in segments[1].reason
    _, small = rp.find_movements(t, x, cutoff=None, min_amplitude=0.35)
    assert small[0].reason == "amplitude 0.299 m below min_amplitude 0.35 m"
    _, strict = rp.find_movements(t, x, cutoff=None, min_peak_speed=2.0)
    assert strict[0].reason == "peak speed 1.12 m/s below min_peak_speed 2 m/s"


def test_touching_the_edges_of_the_recording():
    rate = 200.0
    t = np.arange(int(rate * 1.0)) / rate
    early = rp.minimum_jerk(0.0, 0.2, 0.6, start_time=-0.2)
    late = rp.minimum_jerk(0.0, 0.2, 0.6, start_time=0.7)
    _, a = rp.find_movements(t, early(t), cutoff=None)
    assert [s.reason for s in a] == ["touches the start of the recording"]
    _, b = rp.find_movements(t, late(t), cutoff=None)
    assert [s.reason for s in b] == ["touches the end of the recording"]


def test_gaps_inside_and_around_a_movement():
    t, x = reach_samples(0.6, 0.2, 250.0)
    inside = x.copy()
    inside[200:230] = np.nan  # 0.12 s of missing samples at the peak
    _, segments = rp.find_movements(t, inside)
    assert [s.reason for s in segments] == ["contains a gap of 0.12 s"]
    after = x.copy()
    after[255:300] = np.nan  # from the end of the deceleration on
    _, segments = rp.find_movements(t, after)
    assert segments[0].reason.startswith("ends in a gap of 0.18 s (offset not observed)")
    short = x.copy()
    short[200:205] = np.nan  # 24 ms: interpolated
    _, segments = rp.find_movements(t, short)
    assert [s.accepted for s in segments] == [True]


def test_constant_positions_and_noise_are_not_movements():
    t = np.arange(500) / 250.0
    _, segments = rp.find_movements(t, np.full((500, 3), 0.2))
    assert len(segments) == 1
    assert segments[0].reason.startswith("no movement: the speed is zero throughout (constant positions")
    assert not segments[0].accepted
    for seed in range(5):
        for dims in (1, 3):
            noise = np.random.default_rng(seed).normal(0.0, 1e-4, (500, dims))
            _, segments = rp.find_movements(t, noise)
            assert not any(s.accepted for s in segments), [s.reason for s in segments]


def test_segment_movements_directly_and_its_bad_input():
    t = np.linspace(0, 1, 101)
    speed = np.exp(-(((t - 0.5) / 0.1) ** 2))
    (segment,) = rp.segment_movements(t, speed, threshold=0.5)
    half = 0.1 * math.sqrt(math.log(2))
    assert segment.onset == pytest.approx(0.5 - half, abs=2e-4)  # linear interpolation error
    assert segment.duration == pytest.approx(2 * half, abs=4e-4)
    assert segment.slice == slice(segment.onset_index, segment.offset_index + 1)
    with pytest.raises(DataError, match="equal length"):
        rp.segment_movements(t, speed[:-1])
    with pytest.raises(DataError, match="too few samples"):
        rp.segment_movements([0.0, 1.0], [0.0, 1.0])
    with pytest.raises(DataError, match="strictly increasing"):
        rp.segment_movements(t[::-1], speed)
    with pytest.raises(DataError, match="every sample is NaN"):
        rp.segment_movements(t, np.full_like(t, np.nan))
    with pytest.raises(DataError, match="speed must be >= 0"):
        rp.segment_movements(t, -speed)
    with pytest.raises(InvalidArgumentError, match=r"threshold must be in \(0, 1\)"):
        rp.segment_movements(t, speed, threshold=1.5)
    with pytest.raises(InvalidArgumentError, match="threshold must be finite and > 0"):
        rp.segment_movements(t, speed, threshold=0.0)
    with pytest.raises(InvalidArgumentError, match="min_duration must be finite and >= 0"):
        rp.segment_movements(t, speed, min_duration=-1)
    with pytest.raises(ArgumentTypeError, match="unknown options"):
        rp.find_movements(t, speed, cutof=5.0)


def test_primary_movement():
    rate = 250.0
    t = np.arange(int(rate * 3.0)) / rate
    x = np.where(t < 1.2, rp.minimum_jerk(0.0, 0.1, 0.5, start_time=0.3)(t),
                 rp.minimum_jerk(0.1, 0.4, 0.8, start_time=1.5)(t))
    _, segments = rp.find_movements(t, x, cutoff=None)
    assert rp.primary_movement(segments) is segments[1]
    assert rp.primary_movement(segments, by="first") is segments[0]
    assert rp.primary_movement([s for s in segments if False]) is None
    with pytest.raises(InvalidArgumentError, match="by must be"):
        rp.primary_movement(segments, by="speed")


# --------------------------------------------------------------------------------------------
# vendored real data


def test_tathum_fixtures_give_one_reach_each():
    recordings = rp.read_recordings(DATA / "tathum_aiming", preset="tathum", skip_bad_trials=True)
    for recording in recordings:
        _, segments = rp.find_movements(recording)
        (reach,) = [s for s in segments if s.accepted]
        assert 0.2 < reach.amplitude < 0.25  # ~224 mm (dataset README)
        assert 0.3 < reach.duration < 0.5 and 0.9 < reach.peak_speed < 1.5


def test_kinesis_fixtures_reasons():
    recordings = rp.read_recordings(DATA / "kinesis_rtg" / "rtgData_trials_1_17_22.txt",
                                    preset="kinesis")
    results = {r.trial: rp.find_movements(r) for r in recordings}
    kin1, seg1 = results[1]
    assert kin1.jumps == (0,)  # the stale first frame
    assert seg1[0].accepted and 0.4 < seg1[0].amplitude < 0.5 and 1.0 < seg1[0].peak_speed < 1.3
    assert seg1[-1].reason == "touches the end of the recording"
    assert results[17][1][0].accepted
    assert results[22][1][0].reason.startswith("ends in a gap of 0.6")


# --------------------------------------------------------------------------------------------
# wrong types and options checked without data


@pytest.mark.parametrize("call, message", [
    (lambda t, v: rp.segment_movements([str(x) for x in t], v), "time must hold real numbers"),
    (lambda t, v: rp.segment_movements(t, v > 0.1), "speed must hold real numbers"),
    (lambda t, v: rp.segment_movements(None, v), "time must be an array"),
    (lambda t, v: rp.segment_movements(t, v, threshold="0.05"), "threshold must be a real"),
    (lambda t, v: rp.segment_movements(t, v, dwell=True), "dwell must be a real"),
    (lambda t, v: rp.segment_movements(t, v, min_peak_speed="1"), "min_peak_speed must be"),
    (lambda t, v: rp.primary_movement(5), "segments must be a sequence of Segment"),
    (lambda t, v: rp.primary_movement([1, 2]), "segments must hold Segment objects"),
    (lambda t, v: rp.primary_movement([], by=3), "by must be"),
    (lambda t, v: rp.find_movements(t, np.column_stack([t, t]), min_amplitude="1"),
     "min_amplitude must be a real number"),
    (lambda t, v: rp.find_movements(t, np.column_stack([t, t]), window=3), "unknown options"),
])
def test_wrong_types_are_argument_type_errors(call, message):
    t = np.arange(100) / 100.0
    v = np.sin(np.pi * t) ** 2
    with pytest.raises(ArgumentTypeError, match=message):
        call(t, v)


def test_find_movements_checks_segmentation_options_before_preprocessing():
    with pytest.raises(InvalidArgumentError, match=r"threshold must be in \(0, 1\)"):
        rp.find_movements([0.0, 0.1], [0.0, 0.0], threshold=2.0)   # too short to preprocess


def test_check_options_needs_no_data():
    assert rp.segmentation.check_options() == rp.segmentation.DEFAULTS
    with pytest.raises(InvalidArgumentError, match=r"threshold must be in \(0, 1\), got 5.0"):
        rp.segmentation.check_options(threshold=5)
    with pytest.raises(InvalidArgumentError, match="min_duration must be finite and >= 0"):
        rp.segmentation.check_options(min_duration=math.nan)
