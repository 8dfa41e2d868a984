"""The data pipeline over EVERY trial of the two shared datasets (not vendored).

Skipped unless the datasets are found: $REACHPLAN_SHARED_DATA, else ``../shared/data`` next to
the repository root (where CI keeps them). Nothing may crash; every trial without an accepted
movement must come with a reason; the summaries must match the dataset READMEs and stay stable
under small changes of the filter cutoff and the threshold.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest

import reachplan as rp


def shared_data() -> Path:
    if os.environ.get("REACHPLAN_SHARED_DATA"):
        return Path(os.environ["REACHPLAN_SHARED_DATA"])
    return Path(__file__).resolve().parents[2] / "shared" / "data"


SHARED = shared_data()
pytestmark = pytest.mark.skipif(
    not (SHARED / "tathum_aiming").is_dir() or not (SHARED / "kinesis_rtg").is_dir(),
    reason=f"shared datasets not found at {SHARED} (set REACHPLAN_SHARED_DATA)",
)


def tathum_files():
    folder = SHARED / "tathum_aiming" / "data_3d" / "trajectory_data" / "par1"
    return sorted(folder.glob("par1_trial_*.csv"), key=lambda p: int(re.search(r"\d+$", p.stem).group()))


def run(recordings, **options):
    """First accepted movement (>= 50 mm) per trial, or the reasons why there is none."""
    options.setdefault("min_amplitude", 0.05)
    main, unusable = {}, {}
    for recording in recordings:
        try:
            _, segments = rp.find_movements(recording, **options)
        except rp.DataError as error:  # a clear reason, not a crash
            unusable[recording.trial] = str(error)
            continue
        chosen = rp.primary_movement(segments, by="first")
        if chosen is None:
            reasons = [s.reason for s in segments]
            assert all(reasons), recording.trial
            unusable[recording.trial] = "; ".join(reasons)
        else:
            main[recording.trial] = chosen
    return main, unusable


def medians(segments):
    amplitude = np.median([s.amplitude for s in segments])
    duration = np.median([s.duration for s in segments])
    peak = np.median([s.peak_speed for s in segments])
    return amplitude, duration, peak


def test_tathum_every_trial():
    files = tathum_files()
    assert len(files) == 128
    errors = []
    recordings = rp.read_recordings(files, preset="tathum", skip_bad_trials=True, errors=errors)
    assert sorted(e[1] for e in errors) == [4, 10, 21, 97, 110, 123]  # the empty files (README)
    assert all("the file is empty" in e[2] for e in errors)
    main, unusable = run(recordings)
    assert len(main) + len(unusable) == 122 and len(main) >= 120, unusable
    amplitude, duration, peak = medians(main.values())
    # README: ~224 mm, ~0.41 s, ~1.2 m/s (10 Hz, 5 %); we measure 225 mm, 0.415 s, 1.08 m/s
    assert 0.215 < amplitude < 0.235 and 0.38 < duration < 0.45 and 1.0 < peak < 1.25
    skew = np.median([(s.peak_time - s.onset) / s.duration for s in main.values()])
    assert 0.25 < skew < 0.4  # peak at about a third of the movement (README)
    for cutoff, threshold in ((8.0, 0.05), (12.0, 0.05), (10.0, 0.04), (10.0, 0.06)):
        other, _ = run(recordings, cutoff=cutoff, threshold=threshold)
        a2, d2, p2 = medians(other.values())
        assert abs(a2 / amplitude - 1) < 0.01 and abs(d2 / duration - 1) < 0.05
        assert abs(p2 / peak - 1) < 0.02


def test_kinesis_every_trial():
    recordings = rp.read_recordings(SHARED / "kinesis_rtg" / "rtgData.txt", preset="kinesis")
    assert [r.trial for r in recordings] == list(range(45))
    main, unusable = run(recordings)
    assert len(main) + len(unusable) == 45 and len(main) >= 36, unusable  # 38 found
    starts = {r.trial: r.time[0] for r in recordings}
    reaches = [s for trial, s in main.items() if s.onset - starts[trial] < 1.0]  # not the return
    assert len(reaches) >= 35
    amplitude, duration, peak = medians(reaches)
    # README: the grip point travels ~440 mm in ~1.6 s, strongly right-skewed
    assert 0.40 < amplitude < 0.48 and 1.3 < duration < 1.9 and 0.6 < peak < 1.1
    for cutoff in (8.0, 12.0):
        other, _ = run(recordings, cutoff=cutoff)
        a2, d2, p2 = medians([s for t, s in other.items() if s.onset - starts[t] < 1.0])
        assert abs(a2 / amplitude - 1) < 0.02 and abs(d2 / duration - 1) < 0.05
        assert abs(p2 / peak - 1) < 0.03


def test_the_dataset_folders_read_with_their_presets_give_exactly_the_trials():
    """The real folders hold calibration recordings, a trial log, README and LICENSE files
    next to the trials: the presets' file patterns read the trials only."""
    par1 = SHARED / "tathum_aiming" / "data_3d" / "trajectory_data" / "par1"
    errors = []
    recordings = rp.read_recordings(par1, preset="tathum", skip_bad_trials=True, errors=errors)
    assert sorted(r.trial for r in recordings) == sorted(
        int(re.search(r"\d+$", p.stem).group()) for p in tathum_files()
        if p.stat().st_size > 0)
    assert sorted(trial for _, trial, _ in errors) == [4, 10, 21, 97, 110, 123]
    assert len(recordings) == 122
    kinesis = rp.read_recordings(SHARED / "kinesis_rtg", preset="kinesis")
    assert len(kinesis) == 45 and {Path(r.source).name for r in kinesis} == {"rtgData.txt"}
