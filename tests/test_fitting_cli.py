"""``reachplan fit`` end to end on synthetic CSV files (and a bad one)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import reachplan as rp
from reachplan.cli import main
from reachplan.fitting.synthetic import synthetic_recording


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


def test_fit_command_writes_table_plots_and_summary(files, tmp_path, capsys):
    output, plots = tmp_path / "results.csv", tmp_path / "plots"
    status = main(["fit", *map(str, files), "--models", "minimum_jerk", "beta_profile",
                   "--time-column", "time_ms", "--time-unit", "ms", "--position-columns",
                   "x,y,z", "--length-unit", "mm", "--output", str(output), "--plots",
                   str(plots), "--cutoff", "12", "--threshold", "0.05", "--workers", "1",
                   "--no-progress"])
    assert status == 0
    table = pd.read_csv(output)
    assert len(table) == 6 and (table["status"] == "ok").sum() == 4
    beta = table[(table["model"] == "beta_profile") & (table["status"] == "ok")]
    assert np.allclose(beta["a"], [2.0, 2.5], atol=0.15)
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
