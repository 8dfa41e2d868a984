"""``reachplan fit`` end to end, in process: synthetic CSV files with known parameters, the
shipped fixtures, file discovery, option checks before fitting and the output formats."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import reachplan as rp
from reachplan.cli import DEFAULT_FIT_MODELS, FIT_MODELS, main
from reachplan.fitting.synthetic import synthetic_recording

DATA = Path(__file__).parent / "data"


@pytest.fixture()
def files(tmp_path):
    paths = []
    for k, (a, b) in enumerate([(2.0, 4.0), (2.5, 3.5)]):
        trajectory = rp.beta_profile([0.0, 0.0, 0.0], [200.0, 80.0, 30.0], 0.5, a=a, b=b,
                                     start_time=0.6)  # positions in mm
        t, x = synthetic_recording(trajectory, rate=200.0, noise=0.2, rng=k)
        path = tmp_path / f"trial_{k}.csv"
        pd.DataFrame({"time_ms": 1e3 * t, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2]}).to_csv(
            path, index=False)
        paths.append(path)
    empty = tmp_path / "trial_9.csv"
    empty.write_text("")
    return paths + [empty]


READING = ["--time-column", "time_ms", "--time-unit", "ms", "--position-columns", "x,y,z",
           "--length-unit", "mm", "--workers", "1", "--no-progress"]


def test_fit_command_writes_table_plots_and_summary(files, tmp_path, capsys):
    output, plots = tmp_path / "results.csv", tmp_path / "plots"
    status = main(["fit", *map(str, files), "--models", "minimum_jerk", "beta_profile",
                   *READING, "--output", str(output), "--plots", str(plots), "--cutoff", "12",
                   "--threshold", "0.05"])
    assert status == 0
    table = pd.read_csv(output)
    assert len(table) == 6 and (table["status"] == "ok").sum() == 4
    beta = table[(table["model"] == "beta_profile") & (table["status"] == "ok")]
    assert np.allclose(beta["a"], [2.0, 2.5], atol=0.15)   # the generating shapes
    assert (beta["best_bic"]).all()
    assert np.allclose(beta["end_x"], 0.2, atol=1e-3)  # converted to m
    assert len(list(plots.glob("*.png"))) == 4
    text = capsys.readouterr().out
    assert "4 fits of 3 movements" in text and "best_aic" in text and "empty" in text


def test_fit_command_errors_are_one_line(tmp_path, capsys):
    assert main(["fit", str(tmp_path / "missing.csv"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("reachplan fit: error:") and err.count("\n") == 1
    assert main(["fit", str(tmp_path / "missing.csv"), "--segment", "x", "--no-progress"]) == 2


def test_model_names_are_those_of_the_api():
    assert set(FIT_MODELS) == {"minimum_jerk", "minimum_effort", "beta_profile", "weighted",
                               "minimum_time"}
    assert DEFAULT_FIT_MODELS == ("minimum_jerk", "minimum_effort", "beta_profile")
    assert "beta" not in FIT_MODELS


@pytest.fixture(scope="module")
def reach():
    trajectory = rp.beta_profile([0.0, 0.0], [0.25, 0.05], 0.5, a=2.0, b=4.0, start_time=0.5)
    return synthetic_recording(trajectory, rate=200.0, noise=1e-4, rng=3)


@pytest.mark.parametrize("model", sorted(FIT_MODELS))
def test_every_fix_name_is_a_parameter_that_fit_holds(reach, model):
    """Round trip through the API: fixing each parameter the CLI accepts for ``--fix`` at its
    freely fitted value is accepted by reachplan.fit and gives back that value."""
    t, x = reach
    free = rp.fit(t, x, model=model)
    assert free.ok
    names = ("start_time", "duration", "amplitude", "start", "end") + FIT_MODELS[model].shape
    assert set(names) <= set(free.params)
    for name in names:
        held = rp.fit(t, x, model=model, fixed={name: free.params[name]})
        assert np.allclose(held.params[name], free.params[name], rtol=0, atol=1e-12), name


def _copy_tathum_folder(tmp_path) -> Path:
    folder = tmp_path / "par1"
    shutil.copytree(DATA / "tathum_aiming", folder)
    # what sits next to the trials in the real dataset: calibration recordings and the trial
    # log; and a README.txt, which a suffix filter alone would read as a recording
    shutil.copy(folder / "par1_trial_0.csv", folder / "par1_calibration_1.csv")
    (folder / "par1_tathum.csv").write_text("trials.thisN,target,keep_trial\n0,1,True\n")
    (folder / "README.txt").write_text("notes\n")
    return folder


def test_a_folder_is_read_as_read_recordings_reads_it(tmp_path, capsys):
    folder = _copy_tathum_folder(tmp_path)
    output = tmp_path / "results.csv"
    status = main(["fit", str(folder), "--preset", "tathum", "--models", "minimum_jerk",
                   "--workers", "1", "--no-progress", "-o", str(output)])
    assert status == 0, capsys.readouterr().err
    table = pd.read_csv(output)
    assert sorted(table["movement"]) == ["par1_trial_0", "par1_trial_4", "par1_trial_80"]
    reason = table.set_index("movement").loc["par1_trial_4", "reason"]
    assert "the file is empty" in reason
    expected = [r.source for r in rp.read_recordings(folder, preset="tathum",
                                                     skip_bad_trials=True)]
    assert len(expected) == (table["status"] == "ok").sum() == 2


def test_a_long_format_file_gives_one_movement_per_trial(tmp_path, capsys):
    output = tmp_path / "results.json"
    status = main(["fit", str(DATA / "kinesis_rtg"), "--preset", "kinesis", "--models",
                   "minimum_jerk", "--workers", "1", "--no-progress", "-o", str(output)])
    assert status == 0, capsys.readouterr().err
    rows = json.loads(output.read_text())
    assert sorted(row["movement"] for row in rows) == [
        "rtgData_trials_1_17_22:1", "rtgData_trials_1_17_22:17", "rtgData_trials_1_17_22:22"]


def test_output_format_follows_the_suffix(files, tmp_path, capsys):
    common = ["fit", str(files[0]), "--models", "minimum_jerk", *READING]
    assert main([*common, "-o", str(tmp_path / "r.csv")]) == 0
    assert main([*common, "-o", str(tmp_path / "r.json")]) == 0
    csv_table = pd.read_csv(tmp_path / "r.csv")
    records = json.loads((tmp_path / "r.json").read_text())  # JSON, not CSV
    assert isinstance(records, list) and len(records) == len(csv_table) == 1
    json_table = pd.DataFrame(records)
    assert list(json_table.columns) == list(csv_table.columns)
    for column in ("duration", "amplitude", "aic", "r_squared", "end_x"):
        assert json_table[column].iloc[0] == csv_table[column].iloc[0]  # both exact
    capsys.readouterr()


@pytest.mark.parametrize(
    "argv, contains",
    [
        (["--cutoff", "-5"], "argument --cutoff: cutoff must be positive"),
        (["--cutoff", "abc"], "--cutoff"),
        (["--rate", "100", "--cutoff", "60"], "argument --cutoff: cutoff must be below the "
                                              "Nyquist frequency"),
        (["--threshold", "5"], "argument --threshold: threshold must be in (0, 1), got 5.0"),
        (["--threshold", "0"], "argument --threshold"),
        (["--filter-order", "0"], "argument --filter-order: filter_order must be an integer "
                                  "from 1 to 8, got 0"),
        (["--filter-order", "2.5"], "--filter-order"),
        (["--max-gap", "0"], "argument --max-gap"),
        (["--rate", "-1"], "argument --rate"),
        (["--min-duration", "nan"], "argument --min-duration"),
        (["--dwell", "-1"], "argument --dwell"),
        (["--min-peak-speed", "-1"], "argument --min-peak-speed"),
        (["--margin", "-1"], "argument --margin"),
        (["--segment", "-1"], "argument --segment"),
        (["--segment", "first"], "--segment"),
        (["--workers", "0"], "--workers"),
        (["--fix", "n=3"], "argument --fix: 'n' is not a parameter of --models minimum_jerk"),
        (["--fix", "order"], "argument --fix"),
        (["--fix", "order=3", "--models", "minimum_jerk", "minimum_effort"],
         "'order' is not a parameter of --models minimum_jerk"),
        (["--fix", "duration=-1"], "duration must be positive"),
        (["--fix", "order=0.5", "--models", "minimum_effort"], "order"),
        (["--fix", "a=0.5", "--models", "beta_profile"], "a must be"),
        (["--fix", "normalized_weight=-1", "--models", "weighted"], "weight"),
        (["--fix", "amplitude=0"], "amplitude"),
        (["--fix", "duration=1", "--fix", "duration=2"], "fixed twice"),
        (["--models", "beta"], "invalid choice: 'beta'"),
        (["--time-unit", "fortnights"], "argument --time-unit: time_unit must be one of"),
        (["--length-unit", "-1"], "argument --length-unit"),
        (["--sep", "(("], "argument --sep"),
        (["-o", "results.parquet"], "--output must end in .csv or .json"),
        (["-o", "results.txt"], "--output must end in .csv or .json"),
        (["-o", "/no/such/folder/results.csv"], "does not exist"),
    ],
)
def test_bad_options_stop_before_any_fit(files, tmp_path, monkeypatch, capsys, argv,
                                         contains):
    def no_fit(*arguments, **keywords):
        raise AssertionError("a fit ran with a bad option")

    monkeypatch.setattr(rp, "compare", no_fit)
    monkeypatch.setattr(rp, "fit_batch", no_fit)
    monkeypatch.chdir(tmp_path)
    before = sorted(tmp_path.iterdir())
    status = main(["fit", str(files[0]), *READING, *argv])
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("reachplan fit: error: "), err
    assert contains in lines[0]
    assert sorted(tmp_path.iterdir()) == before   # nothing written
