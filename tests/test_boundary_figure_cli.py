"""Figure 4 and the `reachplan plan` options for natural and weighted entries."""

import io
from contextlib import redirect_stdout

import numpy as np
import pandas as pd
import pytest

import reachplan as rp
from reachplan import cli


def test_figure4_is_registered_and_written(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from reachplan.figures import FIGURES
    from reachplan.figures import boundary  # noqa: F401  (registers figure4)

    paths = FIGURES["figure4"](tmp_path, "png")
    assert paths == [tmp_path / "figure4.png"] and paths[0].stat().st_size > 10_000


def run_plan(*arguments):
    buffer = io.StringIO()
    with redirect_stdout(buffer):
        status = cli.main(["plan", *arguments])
    return status, buffer.getvalue()


def test_plan_accepts_natural_and_weighted_entries():
    status, text = run_plan("--model", "minimum_effort", "--order", "3", "--start", "0",
                            "--end", "1", "--duration", "1", "--rate", "10",
                            "--initial", "0,natural", "--final", "0,natural")
    assert status == 0
    table = pd.read_csv(io.StringIO(text))
    expected = table.time**2 * (2.5 - 2.5 * table.time**2 + table.time**3)
    assert np.max(np.abs(table.position - expected)) <= 1e-14
    status, text = run_plan("--model", "minimum_jerk", "--end", "1", "--duration", "1",
                            "--rate", "2", "--initial", "0,0~wbar=12", "--final", "0,0~12")
    assert status == 0
    table = pd.read_csv(io.StringIO(text))
    assert table.velocity[1] == pytest.approx(15 * 22 / (8 * 24), abs=1e-13)
    status, text = run_plan("--model", "minimum_effort", "--order", "2", "--start", "0~6",
                            "--end", "1~wbar=6", "--duration", "1", "--rate", "1")
    assert status == 0
    table = pd.read_csv(io.StringIO(text))
    assert table.position[0] == pytest.approx(12 / 30, abs=1e-14)


def test_plan_reports_bad_boundary_tokens(capsys):
    with pytest.raises(SystemExit):
        cli.main(["plan", "--initial", "0,weighted"])
    status = cli.main(["plan", "--initial", "natural,natural", "--final", "natural,natural"])
    assert status == 2
    assert "unique optimum" in capsys.readouterr().err
