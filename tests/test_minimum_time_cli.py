"""The minimum-time and bounded-effort models through `reachplan plan` and `reachplan figures`
(in process)."""

import csv
import io
import contextlib

import pytest

from reachplan import bounded_effort, minimum_time
from reachplan.cli import MODELS, main


def _plan(capsys, *arguments):
    assert main(["plan", *arguments]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    return rows


def test_plan_minimum_time_with_a_bound_and_with_a_duration(capsys):
    assert {"minimum_time", "bounded_effort"} <= set(MODELS)
    rows = _plan(capsys, "--model", "minimum_time", "--end", "0.3", "--max-control", "40",
                 "--rate", "1000")
    reach = minimum_time(0.0, 0.3, order=3, max_control=40.0)
    assert float(rows[-1]["time"]) == pytest.approx(reach.duration, rel=1e-15)
    assert float(rows[-1]["position"]) == pytest.approx(0.3, rel=1e-15)
    rows = _plan(capsys, "--model", "minimum_time", "--order", "5", "--duration", "0.8",
                 "--rate", "100")
    assert float(rows[-1]["time"]) == pytest.approx(0.8, rel=1e-15)


def test_plan_bounded_effort(capsys):
    rows = _plan(capsys, "--model", "bounded_effort", "--end", "0.3", "--duration", "1.0",
                 "--max-control", "40", "--intervals", "200", "--rate", "50")
    plan = bounded_effort(0.0, 0.3, 1.0, order=3, max_control=40.0, intervals=200)
    assert float(rows[10]["velocity"]) == pytest.approx(plan(0.2, 1), rel=1e-12)


def test_plan_errors_are_one_line(capsys):
    assert main(["plan", "--model", "bounded_effort", "--duration", "0.5", "--end", "0.3",
                 "--max-control", "40"]) == 2
    assert "T_min" in capsys.readouterr().err
    assert main(["plan", "--model", "minimum_time", "--end", "0", "--max-control", "1"]) == 2
    assert "zero-length" in capsys.readouterr().err


def test_figures_are_registered_and_written(tmp_path, capsys):
    assert main(["figures", "-o", str(tmp_path), "--only", "figure5", "table1_minimum_time",
                 "minimum_time_vs_effort"]) == 0
    names = {p.name for p in tmp_path.iterdir()}
    assert {"figure5.png", "table1_minimum_time.csv", "table1_minimum_time.md",
            "table1_minimum_time_long.csv", "minimum_time_vs_effort.png"} <= names
    table = list(csv.DictReader(open(tmp_path / "table1_minimum_time.csv")))
    for row in table:  # every printed digit of Table I
        digits = len(row["paper"].split(".")[1])
        assert round(float(row["minimum_time"]), digits) == float(row["paper"])
