"""Reading recordings: files, arrays, DataFrames, C3D; units, missing samples, bad input.

Reference values are written into the synthetic files by the tests themselves (known
positions, known units), or counted independently from the raw fixture text.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import reachplan as rp
from reachplan.exceptions import DataError

DATA = Path(__file__).parent / "data"
TATHUM = DATA / "tathum_aiming"
KINESIS = DATA / "kinesis_rtg" / "rtgData_trials_1_17_22.txt"


def write_table(path: Path, rows, header=None, sep=","):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, delimiter=sep)
        if header is not None:
            writer.writerow(header)
        writer.writerows(rows)
    return path


def sample_rows(n=50, rate=100.0):
    t = np.arange(n) / rate
    x = 0.1 * t
    y = 0.2 + 0.0 * t
    z = -0.05 * t
    return t, np.column_stack([x, y, z])


# --------------------------------------------------------------------------------------------
# delimited files


def test_named_columns_with_header_ms_and_mm(tmp_path):
    t, p = sample_rows()
    rows = np.column_stack([t * 1000.0, p * 1000.0])
    path = write_table(tmp_path / "a.csv", rows.tolist(), header=["time", "x", "y", "z"])
    (rec,) = rp.read_recordings(path, time_unit="ms", length_unit="mm")
    np.testing.assert_allclose(rec.time, t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rec.positions, p, rtol=0, atol=1e-12)
    assert rec.dims == 3 and rec.length_unit == "m" and rec.trial == "a"
    assert rec.metadata["position_columns"] == [["x", "y", "z"]]


@pytest.mark.parametrize("sep", [",", "\t", ";", " "])
def test_separator_is_detected(tmp_path, sep):
    t, p = sample_rows()
    path = write_table(tmp_path / "a.txt", np.column_stack([t, p[:, :2]]).tolist(),
                       header=["t", "px", "py"], sep=sep)
    (rec,) = rp.read_recordings(path, position_columns=["px", "py"])
    np.testing.assert_allclose(rec.positions, p[:, :2], atol=1e-12)


def test_numbered_columns_without_header_and_float_units(tmp_path):
    t, p = sample_rows()
    frames = np.arange(t.size) + 1000
    rows = np.column_stack([frames, p * 100.0])  # frame counter at 100 Hz, cm
    path = write_table(tmp_path / "b.csv", rows.tolist())
    (rec,) = rp.read_recordings(path, time_column=0, position_columns=[1, 2, 3],
                                time_unit=0.01, length_unit="cm")
    np.testing.assert_allclose(rec.time - rec.time[0], t, atol=1e-12)
    np.testing.assert_allclose(rec.positions, p, atol=1e-12)
    (rec2,) = rp.read_recordings(path, time_column=0, position_columns=[2], time_unit=0.01,
                                 length_unit=0.01)
    assert rec2.dims == 1
    np.testing.assert_allclose(rec2.positions[:, 0], p[:, 1], atol=1e-12)


def test_markers_are_averaged_and_any_missing_marker_masks_the_sample(tmp_path):
    t, p = sample_rows()
    index = p + np.array([0.01, 0.0, 0.0])
    thumb = p - np.array([0.01, 0.0, 0.0])
    thumb[7] = np.nan
    rows = np.column_stack([t, index, thumb])
    header = ["time", "ix", "iy", "iz", "tx", "ty", "tz"]
    path = write_table(tmp_path / "grip.csv", rows.tolist(), header=header)
    (rec,) = rp.read_recordings(path, markers=[["ix", "iy", "iz"], ["tx", "ty", "tz"]])
    expected = p.copy()
    expected[7] = np.nan
    np.testing.assert_allclose(rec.positions, expected, atol=1e-12)
    assert rec.missing.sum() == 1 and rec.metadata["markers"] == 2


def test_zero_sentinel_masks_3d_samples_but_never_a_1d_coordinate(tmp_path):
    t, p = sample_rows()
    p[5:8] = 0.0  # the Optotrak occlusion code 0,0,0
    p[9, 0] = 0.0  # one coordinate at zero: a position
    path = write_table(tmp_path / "z.csv", np.column_stack([t, p]).tolist(),
                       header=["time", "x", "y", "z"])
    (rec,) = rp.read_recordings(path)
    assert np.flatnonzero(rec.missing).tolist() == [5, 6, 7]
    (one,) = rp.read_recordings(path, position_columns=["x"])  # 1-D: zero is a value
    assert not one.missing.any()
    (kept,) = rp.read_recordings(path, missing_sentinel=None)
    assert not kept.missing.any()


def test_occlusion_column_masks_flagged_rows(tmp_path):
    t, p = sample_rows()
    flag = np.zeros(t.size)
    flag[[3, 4, 20]] = 1
    path = write_table(tmp_path / "o.csv", np.column_stack([t, p, flag]).tolist(),
                       header=["time", "x", "y", "z", "occluded"])
    (rec,) = rp.read_recordings(path, position_columns=["x", "y", "z"], occlusion_columns="occluded")
    assert np.flatnonzero(rec.missing).tolist() == [3, 4, 20]


def test_long_format_file_splits_trials_in_order_of_appearance(tmp_path):
    t, p = sample_rows(20)
    rows = []
    for trial in (7, 2):
        for k in range(t.size):
            rows.append([trial, t[k] + trial, *(p[k] * trial)])
    path = write_table(tmp_path / "long.csv", rows, header=["trial", "time", "x", "y", "z"])
    recs = rp.read_recordings(path, trial_column="trial")
    assert [r.trial for r in recs] == [7, 2]
    np.testing.assert_allclose(recs[1].positions, p * 2, atol=1e-12)
    np.testing.assert_allclose(recs[0].time, t + 7, atol=1e-12)


def test_a_folder_reads_every_table_in_natural_order(tmp_path):
    t, p = sample_rows()
    for k in (10, 2, 1):
        write_table(tmp_path / f"trial_{k}.csv", np.column_stack([t, p]).tolist(),
                    header=["time", "x", "y", "z"])
    (tmp_path / "notes.md").write_text("not data")
    recs = rp.read_recordings(tmp_path)
    assert [r.trial for r in recs] == ["trial_1", "trial_2", "trial_10"]


# --------------------------------------------------------------------------------------------
# arrays and DataFrames


def test_recording_from_arrays_1d_to_3d_and_markers():
    t = np.linspace(0.0, 1.0, 11)
    one = rp.recording_from_arrays(t, 2.0 * t)
    assert one.positions.shape == (11, 1) and one.source == "array"
    two = rp.recording_from_arrays(t * 1000, np.column_stack([t, -t]) * 1000, time_unit="ms",
                                   length_unit="mm", trial="x")
    np.testing.assert_allclose(two.positions, np.column_stack([t, -t]), atol=1e-15)
    markers = np.stack([np.column_stack([t, t, t]), np.column_stack([t + 2, t, t])])
    grip = rp.recording_from_arrays(t, markers)
    np.testing.assert_allclose(grip.positions[:, 0], t + 1, atol=1e-15)
    with pytest.raises(ValueError):
        grip.positions[0, 0] = 3.0  # immutable


def test_dataframe_long_format():
    t, p = sample_rows(15)
    frame = pd.concat(
        [pd.DataFrame({"trial": k, "time": t, "x": p[:, 0] + shift, "y": p[:, 1]})
         for k, shift in (("a", 1.0), ("b", 0.0))]
    )
    recs = rp.recordings_from_dataframe(frame)
    assert [r.trial for r in recs] == ["a", "b"] and recs[0].dims == 2
    np.testing.assert_allclose(recs[1].positions[:, 0], p[:, 0], atol=1e-12)
    single = rp.recordings_from_dataframe(frame[frame.trial == "a"].drop(columns="trial"))
    assert len(single) == 1 and single[0].trial is None


def test_dataframe_errors_name_the_column():
    frame = pd.DataFrame({"trial": [1, 1, 1], "time": [0.0, 0.1, 0.2], "x": [0.0, 1.0, 2.0]})
    with pytest.raises(DataError, match=r"time column 'seconds' not found; columns are: 'trial'"):
        rp.recordings_from_dataframe(frame, time_column="seconds")
    with pytest.raises(DataError, match="position column 'y' not found"):
        rp.recordings_from_dataframe(frame, position_columns=["x", "y"])
    bad = frame.assign(x=[0.0, object(), 2.0])
    with pytest.raises(DataError, match=r"position column 'x' must hold numbers, got <object"):
        rp.recordings_from_dataframe(bad, position_columns=["x"])
    # strings in a DataFrame are a wrong type (a file's text, in contrast, is parsed)
    text = frame.assign(x=["0.0", "1.0", "2"])
    with pytest.raises(rp.ArgumentTypeError, match=r"position column 'x' must hold numbers, "
                                                   r"got the string '0.0' in 3 rows"):
        rp.recordings_from_dataframe(text, position_columns=["x"])
    with pytest.raises(rp.ArgumentTypeError, match="pandas DataFrame"):
        rp.recordings_from_dataframe({"time": [0, 1]})


# --------------------------------------------------------------------------------------------
# bad input


def test_empty_and_header_only_files(tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    with pytest.raises(DataError, match="empty.csv: the file is empty"):
        rp.read_recordings(empty)
    header = tmp_path / "header.csv"
    header.write_text("time,x,y\n")
    with pytest.raises(DataError, match="header but no samples"):
        rp.read_recordings(header)
    with pytest.raises(DataError, match="no such file"):
        rp.read_recordings(tmp_path / "missing.csv")


def test_all_missing_trial(tmp_path):
    t, p = sample_rows()
    path = write_table(tmp_path / "m.csv", np.column_stack([t, p * 0.0]).tolist(),
                       header=["time", "x", "y", "z"])
    with pytest.raises(DataError, match="all 50 samples are missing"):
        rp.read_recordings(path)


def test_time_not_increasing(tmp_path):
    t, p = sample_rows()
    t[10] = t[9]
    path = write_table(tmp_path / "t.csv", np.column_stack([t, p]).tolist(), header=["time", "x", "y", "z"])
    with pytest.raises(DataError, match="strictly increasing.*samples 9 and 10"):
        rp.read_recordings(path)


def test_implausible_units_are_refused_with_a_hint(tmp_path):
    t, p = sample_rows()
    path = write_table(tmp_path / "u.csv", np.column_stack([t * 1000, p * 1000]).tolist(),
                       header=["time", "x", "y", "z"])
    with pytest.raises(DataError, match="median time step is 10 s.*time_unit='ms'"):
        rp.read_recordings(path, length_unit="mm")
    with pytest.raises(DataError, match="u.csv: with length_unit='m' the positions span 49 m.*length_unit='mm'") as info:
        rp.read_recordings(path, time_unit="ms")
    assert info.value.argument == "length_unit"
    (rec,) = rp.read_recordings(path, check_units=False)  # explicit opt-out
    assert rec.positions[-1, 0] == pytest.approx(49.0)
    # a bad unit is a bad argument, not bad data: never skipped as a bad trial
    with pytest.raises(rp.InvalidArgumentError, match="time_unit must be one of") as info:
        rp.read_recordings(path, time_unit="minutes", skip_bad_trials=True)
    assert not isinstance(info.value, DataError)
    with pytest.raises(rp.InvalidArgumentError, match="length_unit must be a positive"):
        rp.read_recordings(path, length_unit=-1.0)


def test_mixed_time_units_warn(tmp_path):
    t = np.arange(100) / 100.0
    t[60:] = t[60:] * 1000.0  # the second part written in ms
    p = np.column_stack([t * 0, t * 0 + 0.1])
    path = write_table(tmp_path / "mix.csv", np.column_stack([t, p]).tolist(), header=["time", "x", "y"])
    with pytest.warns(UserWarning, match="mixed time units"):
        rp.read_recordings(path)


def test_wrong_column_names_in_a_file(tmp_path):
    t, p = sample_rows()
    path = write_table(tmp_path / "c.csv", np.column_stack([t, p]).tolist(), header=["time", "x", "y", "z"])
    with pytest.raises(DataError, match=r"c\.csv: position column 'X' not found; columns are: 'time', 'x'"):
        rp.read_recordings(path, position_columns=["X", "Y"])
    with pytest.raises(DataError, match="column number 9 is out of range"):
        rp.read_recordings(path, position_columns=[9])
    with pytest.raises(rp.InvalidArgumentError, match="either position_columns or markers"):
        rp.read_recordings(path, position_columns=["x"], markers=[["x"], ["y"]])
    wide = write_table(tmp_path / "w.csv", np.column_stack([t, p, p]).tolist(),
                       header=["time", "a", "b", "c", "d", "e", "f"])
    with pytest.raises(DataError, match="cannot tell the position columns"):
        rp.read_recordings(wide)
    with pytest.raises(rp.InvalidArgumentError, match="preset must be one of"):
        rp.read_recordings(path, preset="vicon")


def test_unparsable_cells(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("time,x,y\n0.0,1.0,2.0\n0.01,abc,2.0\n0.02,1.0,2.0\n0.03,1.0,2.0\n")
    with pytest.raises(DataError, match="position column 'x' must hold numbers, got 'abc'"):
        rp.read_recordings(path)


def test_skip_bad_trials_collects_reasons(tmp_path):
    t, p = sample_rows()
    write_table(tmp_path / "good.csv", np.column_stack([t, p]).tolist(), header=["time", "x", "y", "z"])
    (tmp_path / "empty.csv").write_text("")
    errors = []
    recs = rp.read_recordings(tmp_path, skip_bad_trials=True, errors=errors)
    assert [r.trial for r in recs] == ["good"]
    assert errors[0][1] == "empty" and "empty" in errors[0][2]


# --------------------------------------------------------------------------------------------
# vendored real-data fixtures


def test_tathum_fixtures_read_with_the_preset():
    errors = []
    recs = rp.read_recordings(TATHUM, preset="tathum", skip_bad_trials=True, errors=errors)
    assert sorted(r.trial for r in recs) == [0, 80]
    assert [e[1] for e in errors] == [4]
    raw = np.loadtxt(TATHUM / "par1_trial_80.csv", delimiter=",")
    rec = next(r for r in recs if r.trial == 80)
    np.testing.assert_allclose(rec.positions, raw[:, 2:] / 1000.0, rtol=1e-15)
    # time from the Optotrak frame counter: exactly 4 ms steps
    np.testing.assert_allclose(np.diff(rec.time), 0.004, rtol=1e-9)
    assert rec.rate == pytest.approx(250.0)
    with pytest.raises(DataError, match="par1_trial_4.csv: the file is empty"):
        rp.read_recordings(TATHUM / "par1_trial_4.csv", preset="tathum")


def test_tathum_zero_coded_occlusions_are_masked(tmp_path):
    lines = (TATHUM / "par1_trial_0.csv").read_text().splitlines()
    for k in (100, 101, 102):
        fields = lines[k].split(",")
        lines[k] = ",".join(fields[:2] + ["0.000000000000000000e+00"] * 3)
    path = tmp_path / "par1_trial_0.csv"
    path.write_text("\n".join(lines) + "\n")
    (rec,) = rp.read_recordings(path, preset="tathum")
    assert np.flatnonzero(rec.missing).tolist() == [100, 101, 102]
    assert rec.metadata["missing_samples"] == 3


def test_kinesis_fixture_grip_point_and_occlusions():
    recs = rp.read_recordings(KINESIS, preset="kinesis")
    assert [r.trial for r in recs] == [1, 17, 22]
    raw = pd.read_csv(KINESIS, sep="\t")
    for rec in recs:
        rows = raw[raw.trialN == rec.trial]
        occluded = rows.fingersOccluded.to_numpy() != 0
        assert np.array_equal(rec.missing, occluded)
        index = rows[["indexXraw", "indexYraw", "indexZraw"]].to_numpy()
        thumb = rows[["thumbXraw", "thumbYraw", "thumbZraw"]].to_numpy()
        grip = (index + thumb) / 2000.0
        np.testing.assert_allclose(rec.positions[~occluded], grip[~occluded], rtol=1e-14)
        np.testing.assert_allclose(rec.time, rows.globalTime.to_numpy() / 1000.0, rtol=1e-15)
    assert recs[1].missing.sum() == 32 and recs[2].missing.sum() == 62


def test_preset_options_can_be_overridden():
    (rec,) = rp.read_recordings(TATHUM / "par1_trial_0.csv", preset="tathum", time_column=0,
                                time_unit="s", position_columns=[2, 4])
    raw = np.loadtxt(TATHUM / "par1_trial_0.csv", delimiter=",")
    np.testing.assert_allclose(rec.time, raw[:, 0])
    assert rec.dims == 2
    recs = rp.read_recordings(KINESIS, preset="kinesis", markers=[["indexXraw", "indexYraw", "indexZraw"]],
                              occlusion_columns=[])
    assert not recs[1].missing.any()
    # None means "not given": a CLI may pass None for every option it did not set
    same = rp.read_recordings(KINESIS, preset="kinesis", time_column=None, position_columns=None,
                              markers=None, trial_column=None, occlusion_columns=None,
                              time_unit=None, length_unit=None)
    assert [r.missing.sum() for r in same] == [0, 32, 62]


# --------------------------------------------------------------------------------------------
# C3D


def write_c3d(path, labels, points, rate, invalid=()):
    ezc3d = pytest.importorskip("ezc3d")
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    data = np.ones((4, len(labels), points.shape[-1]))
    data[:3] = points
    c3d["data"]["points"] = data
    residuals = np.zeros((1, len(labels), points.shape[-1]))
    for marker, frame in invalid:
        residuals[0, marker, frame] = -1.0  # the C3D code of an invalid sample
    c3d["data"]["meta_points"] = {
        "residuals": residuals,
        "camera_masks": np.zeros((7, len(labels), points.shape[-1]), dtype=bool),
    }
    c3d.write(str(path))
    return path


def test_c3d_markers(tmp_path):
    n, rate = 60, 100.0
    t = np.arange(n) / rate
    index = np.stack([np.linspace(0, 200, n), np.full(n, 5.0), np.full(n, 7.0)])
    thumb = index + np.array([[10.0], [0.0], [0.0]])
    index[:, 10] = np.nan  # an invalid sample
    points = np.stack([index, thumb], axis=1)  # (3, markers, frames), mm
    path = write_c3d(tmp_path / "reach.c3d", ["index", "thumb"], points, rate, invalid=[(1, 30)])
    (rec,) = rp.read_recordings(path, markers=["index", "thumb"])
    np.testing.assert_allclose(rec.time, t, atol=1e-12)
    expected = (np.stack([np.linspace(0, 200, n) + 5.0, np.full(n, 5.0), np.full(n, 7.0)]).T) / 1000
    assert np.flatnonzero(rec.missing).tolist() == [10, 30]
    (one,) = rp.read_recordings(path, markers=["thumb"], length_unit="mm")
    assert np.flatnonzero(one.missing).tolist() == [30]
    np.testing.assert_allclose(rec.positions[~rec.missing], expected[~rec.missing], rtol=1e-6)
    with pytest.raises(DataError, match="marker 'wrist' not found"):
        rp.read_recordings(path, markers=["wrist"])
    with pytest.raises(DataError, match="pass markers"):
        rp.read_recordings(path)


def test_c3d_without_ezc3d_says_how_to_install(tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_ezc3d(name, *args, **kwargs):
        if name == "ezc3d":
            raise ImportError("no ezc3d")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ezc3d)
    path = tmp_path / "x.c3d"
    path.write_bytes(b"\x00" * 512)
    with pytest.raises(DataError, match=r"pip install reachplan\[c3d\]"):
        rp.read_recordings(path)


def test_the_kinesis_time_column_resets_and_is_refused_by_trial():
    with pytest.raises(DataError, match=r"\(trial 1\): time stamps must be strictly increasing, "
                                        r"got 117.07508 then 10.9615 at samples 8 and 9"):
        rp.read_recordings(KINESIS, preset="kinesis", time_column="time")


def test_named_column_in_a_file_without_header(tmp_path):
    t, p = sample_rows()
    path = write_table(tmp_path / "n.csv", np.column_stack([t, p]).tolist())
    with pytest.raises(DataError, match=r"position column 'x' not found; columns are: 0, 1, 2, 3"):
        rp.read_recordings(path, position_columns=["x"])


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(derandomize=True, deadline=None, max_examples=40)
@given(
    seed=st.integers(0, 2**31),
    dims=st.integers(1, 3),
    time_unit=st.sampled_from(["s", "ms", "us"]),
    length_unit=st.sampled_from(["m", "cm", "mm", 0.0254]),
    sep=st.sampled_from([",", "\t", ";", " "]),
    header=st.booleans(),
    rate=st.floats(50.0, 1000.0),
)
def test_round_trip_through_a_file(tmp_path_factory, seed, dims, time_unit, length_unit, sep,
                                   header, rate):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 80))
    t = 3.0 + np.cumsum(rng.uniform(0.5, 1.5, n)) / rate
    p = rng.uniform(-0.5, 0.5, (n, dims))
    per_second = {"s": 1.0, "ms": 1e-3, "us": 1e-6}[time_unit]
    per_metre = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}.get(length_unit, length_unit)
    rows = np.column_stack([t / per_second, p / per_metre])
    names = ["time"] + ["x", "y", "z"][:dims]
    path = tmp_path_factory.mktemp("rt") / "trial.txt"
    with open(path, "w") as handle:
        if header:
            handle.write(sep.join(names) + "\n")
        for row in rows:
            handle.write(sep.join(repr(float(v)) for v in row) + "\n")
    (rec,) = rp.read_recordings(path, time_unit=time_unit, length_unit=length_unit,
                                position_columns=None if header else list(range(1, dims + 1)))
    np.testing.assert_allclose(rec.time, t, rtol=1e-14)
    np.testing.assert_allclose(rec.positions, p, rtol=1e-13, atol=1e-15)


def test_recordings_pickle_for_process_pools_and_dask():
    import pickle

    (rec,) = rp.read_recordings(TATHUM / "par1_trial_0.csv", preset="tathum")
    back = pickle.loads(pickle.dumps(rec))
    assert np.array_equal(back.positions, rec.positions) and back.trial == 0
    assert dict(back.metadata) == dict(rec.metadata) and not back.positions.flags.writeable
    kin = pickle.loads(pickle.dumps(rp.preprocess(rec)))
    assert not kin.speed.flags.writeable and kin.rate == pytest.approx(250.0)
    frame = rec.to_dataframe()
    assert list(frame.columns) == ["time", "x", "y", "z"] and len(frame) == len(rec)


def test_preset_markers_and_columns_override_each_other():
    (rec,) = rp.read_recordings(TATHUM / "par1_trial_0.csv", preset="tathum", markers=[[2, 3], [3, 4]])
    raw = np.loadtxt(TATHUM / "par1_trial_0.csv", delimiter=",")
    np.testing.assert_allclose(rec.positions, (raw[:, 2:4] + raw[:, 3:5]) / 2000, rtol=1e-14)


def test_trial_column_with_mixed_and_missing_values():
    frame = pd.DataFrame({"trial": ["a", 2, "a", 2, "a", 2], "time": [0, 0, 1, 1, 2, 2.0],
                          "x": [0, 5, 1, 6, 2, 7.0]})
    recs = rp.recordings_from_dataframe(frame)
    assert [r.trial for r in recs] == ["a", 2]
    np.testing.assert_array_equal(recs[1].positions[:, 0], [5, 6, 7])
    with pytest.raises(DataError, match="trial column 'trial' is empty in 1 rows"):
        rp.recordings_from_dataframe(frame.assign(trial=["a", None, "a", 2, "a", 2]))


# --------------------------------------------------------------------------------------------
# which files of a folder are recordings (the one discovery of read_recordings and the CLI)


def test_folders_leave_out_documentation_and_hidden_files(tmp_path):
    t, p = sample_rows()
    for name in ("trial_1.csv", "trial_2.TXT", "b.tsv"):
        write_table(tmp_path / name, np.column_stack([t, p]).tolist(),
                    header=["time", "x", "y", "z"])
    for name in ("README.md", "README.txt", "LICENSE", "license.txt", "CHANGES.csv",
                 ".trial_0.csv", "._trial_1.csv", "notes.md"):
        (tmp_path / name).write_text("not a recording\n")
    (tmp_path / "sub.csv").mkdir()   # a folder with a recording's suffix
    names = [p.name for p in rp.recordings.recording_files(tmp_path)]
    assert names == ["b.tsv", "trial_1.csv", "trial_2.TXT"]
    assert [r.source for r in rp.read_recordings(tmp_path)] == [
        str(tmp_path / name) for name in names]
    # a file named explicitly is always read, whatever its name
    assert rp.recordings.recording_files(tmp_path / "notes.md") == [tmp_path / "notes.md"]


def test_a_preset_reads_only_its_recordings_from_a_folder(tmp_path):
    folder = tmp_path / "par1"
    folder.mkdir()
    for name in ("par1_trial_0.csv", "par1_trial_80.csv", "LICENSE", "README.md"):
        (folder / name).write_bytes((TATHUM / name).read_bytes())
    # next to the trials in the real dataset: calibration recordings and the trial log
    (folder / "par1_calibration_1.csv").write_bytes((TATHUM / "par1_trial_0.csv").read_bytes())
    (folder / "par1_tathum.csv").write_text("trials.thisN,target,keep_trial\n0,1,True\n")
    recordings = rp.read_recordings(folder, preset="tathum")
    assert [r.trial for r in recordings] == [0, 80]
    assert len(rp.read_recordings(folder, preset="tathum", pattern="*calibration*")) == 1
    assert rp.recordings.PRESETS["tathum"]["pattern"] == "*trial*.csv"
    with pytest.raises(DataError, match="holds no files matching '\\*.c3d'"):
        rp.read_recordings(folder, pattern="*.c3d")


# --------------------------------------------------------------------------------------------
# options are checked before any file is read, and never skipped as a bad trial


@pytest.mark.parametrize("options, error, message", [
    ({"time_unit": "minutes"}, rp.InvalidArgumentError, "time_unit must be one of"),
    ({"length_unit": True}, rp.ArgumentTypeError, "length_unit must be one of"),
    ({"missing_sentinel": "0"}, rp.ArgumentTypeError, "missing_sentinel must be a real"),
    ({"check_units": "no"}, rp.ArgumentTypeError, "check_units must be True or False"),
    ({"skip_bad_trials": 1}, rp.ArgumentTypeError, "skip_bad_trials must be True or False"),
    ({"errors": {}}, rp.ArgumentTypeError, "errors must be a list or None"),
    ({"format": "xls"}, rp.InvalidArgumentError, "format must be one of"),
    ({"preset": 5}, rp.ArgumentTypeError, "preset must be one of"),
    ({"sep": 5}, rp.ArgumentTypeError, "sep must be a str"),
    ({"sep": "(("}, rp.InvalidArgumentError, "sep must be one character or a regular"),
    ({"header": "yes"}, rp.ArgumentTypeError, "header must be"),
    ({"header": -1}, rp.InvalidArgumentError, "header must be a row number >= 0"),
    ({"pattern": 5}, rp.ArgumentTypeError, "pattern must be a str"),
    ({"time_column": 2.5}, rp.ArgumentTypeError, "time_column must name a column"),
    ({"time_column": True}, rp.ArgumentTypeError, "time_column must name a column"),
    ({"trial_column": ["trial"]}, rp.ArgumentTypeError, "trial_column must name a column"),
    ({"position_columns": ["x"] * 4}, rp.InvalidArgumentError, "1 to 3 columns"),
    ({"position_columns": [None]}, rp.ArgumentTypeError, "position_columns must name"),
    ({"markers": "x"}, rp.InvalidArgumentError, "markers must be a non-empty list"),
    ({"markers": [["x", "y"], ["z"]]}, rp.InvalidArgumentError, "same number"),
    ({"occlusion_columns": 1.5}, rp.ArgumentTypeError, "occlusion_columns must be"),
])
def test_bad_reading_options_are_refused_before_reading(tmp_path, options, error, message):
    empty = tmp_path / "empty.csv"
    empty.write_text("")   # a bad trial that skip_bad_trials would skip
    with pytest.raises(error, match=message) as info:
        rp.read_recordings(empty, **{"skip_bad_trials": True, **options})
    assert not isinstance(info.value, DataError)   # an argument, not the data
    assert info.value.argument == next(iter(options))


# --------------------------------------------------------------------------------------------
# wrong types are ArgumentTypeError, never silently converted


@pytest.mark.parametrize("call, message", [
    (lambda t, p: rp.recording_from_arrays([str(v) for v in t], p), "time must hold real"),
    (lambda t, p: rp.recording_from_arrays(t, p > 0.1), "positions must hold real numbers"),
    (lambda t, p: rp.recording_from_arrays(t, None), "positions must be an array"),
    (lambda t, p: rp.recording_from_arrays(t, [[0.0, "a"]] * len(t)), "positions must hold"),
    (lambda t, p: rp.recording_from_arrays(t, p, occluded=["yes"] * len(t)), "occluded must"),
    (lambda t, p: rp.recording_from_arrays(t, p, time_unit=None), "time_unit must be one of"),
    (lambda t, p: rp.recording_from_arrays(t, p, check_units=1), "check_units must be"),
    (lambda t, p: rp.recording_from_arrays(t, p, source=5), "source must be a str"),
    (lambda t, p: rp.recording_from_arrays(t, p, metadata=[1]), "metadata must be a mapping"),
    (lambda t, p: rp.Recording(t, [str(v) for v in t]), "positions must hold real numbers"),
    (lambda t, p: rp.Recording(t, p, metadata=5), "metadata must be a mapping"),
    (lambda t, p: rp.read_recordings(5), "paths must be a path"),
    (lambda t, p: rp.read_recordings([Path("a.csv"), 5]), "paths must hold file paths"),
    (lambda t, p: rp.recordings_from_dataframe(pd.DataFrame({"time": t, "x": p[:, 0]}),
                                               time_column=["time"]), "time_column must"),
])
def test_wrong_types_are_argument_type_errors(call, message):
    t, p = sample_rows()
    with pytest.raises(rp.ArgumentTypeError, match=message):
        call(t, p)


@pytest.mark.parametrize("frame, message", [
    (pd.DataFrame({"time": np.arange(5) / 10, "x": [True, False, True, True, False]}),
     "must hold numbers, got booleans"),
    (pd.DataFrame({"time": pd.date_range("2020", periods=5, freq="10ms"),
                   "x": np.arange(5.0)}), "got datetime64"),
    (pd.DataFrame(np.zeros((5, 3)), columns=["time", "x", "x"]), "appears 2 times"),
])
def test_dataframe_columns_that_are_not_numbers(frame, message):
    with pytest.raises(DataError, match=message):
        rp.recordings_from_dataframe(frame, position_columns=["x"])


def test_unreadable_files_are_data_errors_naming_the_file(tmp_path):
    binary = tmp_path / "binary.csv"
    binary.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(DataError, match="binary.csv: cannot parse as a table"):
        rp.read_recordings(binary)
    with pytest.raises(DataError, match="cannot read as C3D|needs the optional dependency"):
        rp.read_recordings(binary, format="c3d")
