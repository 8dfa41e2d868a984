"""Every ```python block of docs/tutorial-planning.md runs, in order, in one namespace."""

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

TUTORIAL = Path(__file__).resolve().parent.parent / "docs" / "tutorial-planning.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.DOTALL | re.MULTILINE)


def test_tutorial_has_code():
    assert len(python_blocks(TUTORIAL.read_text(encoding="utf-8"))) >= 8


def test_tutorial_code_blocks_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__tutorial__"}
    try:
        for index, block in enumerate(python_blocks(TUTORIAL.read_text(encoding="utf-8"))):
            try:
                exec(compile(block, f"{TUTORIAL.name}, block {index + 1}", "exec"), namespace)
            except Exception as error:  # pragma: no cover - shown on failure
                pytest.fail(f"block {index + 1} failed: {error!r}\n{block}")
    finally:
        plt.close("all")
    printed = capsys.readouterr().out
    # A few of the printed claims, checked against the text's own independent numbers.
    assert "1.875" in printed
    assert "InvalidArgumentError duration must be positive and finite" in printed
    for name in ("reach.csv", "reach.png", "orders.png"):
        assert (tmp_path / name).stat().st_size > 0
    reach = namespace["reach"]
    assert reach.cost() == pytest.approx(0.5 * 0.3**2 * 0.5**-5 * 720, rel=1e-14)
    assert namespace["early"].peak_speed_time == pytest.approx(0.125, rel=1e-12)
    moving = namespace["moving"]
    assert moving(0.0, 1) == pytest.approx(0.2, abs=1e-14)
    assert moving(0.5, 2) == pytest.approx(-1.0, abs=1e-12)
