"""docs/tutorial-fitting.md and the fitting examples run from a clone, on the fixtures shipped in
tests/data (no shared datasets needed)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "docs" / "tutorial-fitting.md"


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_tutorial_code_blocks_run(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    blocks = re.findall(r"```python\n(.*?)```", TUTORIAL.read_text(), flags=re.S)
    assert len(blocks) >= 8
    # as from the root of a clone, but writing its figure into a temporary folder
    (tmp_path / "tests").symlink_to(ROOT / "tests", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(TUTORIAL), "exec"), namespace)  # noqa: S102
    assert (tmp_path / "tathum_trial_80_beta_profile.png").exists()
    result = namespace["result"]
    assert result.model == "beta_profile" and result.converged and not result.warnings
    # the numbers the tutorial prints for trial 80
    assert round(result.params["a"], 2) == 1.69 and round(result.params["b"], 2) == 4.23
    summary = namespace["summary"]
    assert summary.loc["beta_profile", "best_bic"] == 4
    assert summary.loc["beta_profile", "failed"] == 1  # kinesis trial 22: occluded offset


def test_fit_script_runs_on_the_fixtures(capsys):
    script = _load(ROOT / "docs" / "scripts" / "fit_shared_data.py")
    script.main([str(ROOT / "tests" / "data")])
    out = capsys.readouterr().out
    assert "unreadable files: [('par1_trial_4.csv', 'the file is empty')]" in out
    assert "=== tathum: 2 recordings" in out and "=== kinesis: 3 recordings" in out
    assert "BIC winners {'beta_profile': 2}" in out


def test_survey_example_runs_on_the_fixtures(capsys):
    example = _load(ROOT / "examples" / "survey_shared_data.py")
    assert example.main([str(ROOT / "tests" / "data")]) == 0
    out = capsys.readouterr().out
    assert "tathum_aiming: 3 trials, 2 read, 2 with an accepted movement" in out
    assert "kinesis_rtg: 3 trials, 3 read, 2 with an accepted movement" in out


@pytest.mark.parametrize("path", ["docs/scripts/fit_shared_data.py", "examples/survey_shared_data.py"])
def test_examples_default_to_the_fixtures(path, monkeypatch):
    monkeypatch.delenv("REACHPLAN_SHARED_DATA", raising=False)
    module = _load(ROOT / path)
    folder = module.data_folder() if hasattr(module, "data_folder") else module.shared_data_folder()
    assert folder == ROOT / "tests" / "data"
