"""reachplan.figures: Figures 1-3 and Table I (minimum-effort column)."""

import importlib
from fractions import Fraction
from math import factorial

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

import reachplan.figures as figures  # noqa: E402
from reachplan.exceptions import InvalidArgumentError  # noqa: E402
from reachplan.figures import minimum_effort as effort_figures  # noqa: E402


def exact_midpoint_velocity(n: int) -> Fraction:
    """xbar'(1/2) of I_tau(n, n): (1/2)^(2n-2) / B(n, n) = (2n-1)! / ((n-1)!^2 4^(n-1)),
    exact rational arithmetic (independent of reachplan)."""
    return Fraction(factorial(2 * n - 1), factorial(n - 1) ** 2 * 4 ** (n - 1))


# The minimum-effort column of the paper's Table I as printed (3 decimals).
PAPER_TABLE1 = [1.0, 1.5, 1.875, 2.188, 2.461, 2.707, 2.933, 3.142]


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_minimum_effort_column_is_exact_for_n_up_to_20():
    orders = list(range(1, 21))
    values = effort_figures.minimum_effort_midpoint_velocity(orders)
    for n, value in zip(orders, values):
        assert value == pytest.approx(float(exact_midpoint_velocity(n)), rel=4e-15), n


def test_minimum_effort_column_matches_the_paper_to_its_printed_digits():
    values = effort_figures.minimum_effort_midpoint_velocity(range(1, 9))
    for printed, value in zip(PAPER_TABLE1, values):
        assert abs(value - printed) <= 0.0005 + 1e-12


def test_table1_files(tmp_path):
    paths = figures.generate(tmp_path, names=["table1", "table1_minimum_effort"])
    assert sorted(p.name for p in paths) == ["table1.csv", "table1.md",
                                            "table1_minimum_effort.csv",
                                            "table1_minimum_effort.md"]
    table = pd.read_csv(tmp_path / "table1.csv")
    assert list(table["n"]) == list(range(1, 9))
    assert "minimum effort" in table.columns
    long = pd.read_csv(tmp_path / "table1_minimum_effort.csv")
    assert list(long.columns) == ["n", "minimum effort"]
    assert list(long["n"]) == list(range(1, 21))
    for n, value in zip(long["n"], long["minimum effort"]):
        # CSV keeps full precision (shortest round-trip repr).
        assert value == pytest.approx(float(exact_midpoint_velocity(int(n))), rel=4e-15)
    markdown = (tmp_path / "table1.md").read_text()
    assert "| 4 | 2.1875 |" in markdown
    assert markdown.count("\n|") == 1 + 1 + 8   # header, separator, 8 rows


def test_table_writer_joins_every_registered_column(tmp_path, monkeypatch):
    monkeypatch.setitem(figures.TABLE1_COLUMNS, "twice n", lambda orders: [2.0 * n for n in orders])
    figures.write_table(tmp_path / "joined", [1, 2, 3])
    table = pd.read_csv(tmp_path / "joined.csv")
    # Every registered column, in registration order, then the one added here.
    assert list(table.columns) == ["n", *[c for c in figures.TABLE1_COLUMNS if c != "twice n"],
                                   "twice n"]
    assert "minimum effort" in table.columns
    assert list(table["twice n"]) == [2.0, 4.0, 6.0]
    with pytest.raises(InvalidArgumentError, match="columns"):
        figures.table1([1], columns=["no such column"])


def velocity_lines(function, tmp_path):
    paths = function(tmp_path, "png")
    assert all(p.exists() and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in paths)
    panel = plt.gcf().axes[0]
    assert "velocity" in panel.get_ylabel() and "time" in panel.get_xlabel()
    assert plt.gcf()._suptitle.get_text().startswith("Fig.")
    return panel


def test_figure1_has_the_ten_orders(tmp_path):
    panel = velocity_lines(effort_figures.figure1, tmp_path)
    lines = panel.get_lines()
    assert len(lines) == 10
    labels = [t.get_text() for t in panel.get_legend().get_texts()]
    assert labels == [f"n = {n}" for n in range(1, 11)]
    for n, line in zip(range(1, 11), lines):
        s, v = line.get_xdata(), line.get_ydata()
        middle = np.argmin(abs(s - 0.5))
        assert s[middle] == 0.5
        assert v[middle] == pytest.approx(float(exact_midpoint_velocity(n)), rel=1e-13)


def test_figure2_thick_integer_thin_fractional(tmp_path):
    import mpmath

    panel = velocity_lines(effort_figures.figure2, tmp_path)
    lines = panel.get_lines()
    assert len(lines) == 5
    widths = {line.get_label(): line.get_linewidth() for line in lines}
    assert widths["n = 3 (integer)"] > widths["n = 3.5 (fractional)"]
    assert widths["n = 4 (integer)"] > widths["n = 3.25 (fractional)"]
    # Fractional mid-point velocity: (1/2)^(2a-2) / B(a, a) at 50 digits (mpmath).
    mpmath.mp.dps = 50
    for line, (order, _) in zip(lines, effort_figures.FIGURE2_ORDERS):
        s, v = line.get_xdata(), line.get_ydata()
        a = mpmath.mpf(order)
        expected = mpmath.mpf(0.5) ** (2 * a - 2) / mpmath.beta(a, a)
        assert v[np.argmin(abs(s - 0.5))] == pytest.approx(float(expected), rel=1e-12)


def test_figure3_beta_profiles_peak_where_expected(tmp_path):
    panel = velocity_lines(effort_figures.figure3, tmp_path)
    curves = panel.get_lines()[:len(effort_figures.FIGURE3_SHAPES)]
    labels = [t.get_text() for t in panel.get_legend().get_texts()]
    assert len(labels) == 5 and "symmetric" in labels[0]
    for line, (a, b) in zip(curves, effort_figures.FIGURE3_SHAPES):
        s, v = line.get_xdata(), line.get_ydata()
        assert abs(s[np.argmax(v)] - (a - 1) / (a + b - 2)) <= 1 / 800


def test_generate_writes_everything_with_progress(tmp_path):
    reported = []
    written = figures.generate(tmp_path / "out", image_format="svg",
                               progress=lambda name, paths, seconds: reported.append(name))
    assert reported == figures.item_names()
    assert {"figure1", "figure2", "figure3", "table1", "table1_minimum_effort"} <= set(reported)
    assert all(p.exists() for p in written)
    assert (tmp_path / "out" / "figure1.svg").read_text().lstrip().startswith("<?xml")
    assert plt.get_fignums() == []   # generate closes what it opened
    assert reported.index("figure3") < reported.index("table1")


def test_generate_rejects_bad_names_and_formats(tmp_path):
    with pytest.raises(InvalidArgumentError, match="names"):
        figures.generate(tmp_path, names=["figure99"])
    with pytest.raises(InvalidArgumentError, match="image_format"):
        figures.generate(tmp_path, image_format="bmp")


def test_optional_model_modules_are_skipped_only_when_they_themselves_are_missing(monkeypatch):
    real_import = importlib.import_module
    calls = []

    def fake_import(name, package=None):
        calls.append(name)
        if name.endswith(".boundary"):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        if name.endswith(".minimum_time"):
            raise ModuleNotFoundError("No module named 'some_dependency'",
                                      name="some_dependency")
        return real_import(name, package)

    monkeypatch.setattr(importlib, "import_module", fake_import)
    with pytest.raises(ModuleNotFoundError, match="some_dependency"):
        figures.item_names()
    assert calls == ["reachplan.figures.minimum_effort", "reachplan.figures.boundary",
                     "reachplan.figures.minimum_time"]
