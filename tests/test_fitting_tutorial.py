"""Every python block of docs/tutorial-fitting.md runs (needs the shared datasets)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "docs" / "tutorial-fitting.md"


def shared_data() -> Path:
    if os.environ.get("REACHPLAN_SHARED_DATA"):
        return Path(os.environ["REACHPLAN_SHARED_DATA"])
    return Path(__file__).resolve().parents[2] / "shared" / "data"


SHARED = shared_data()


@pytest.mark.skipif(not (SHARED / "tathum_aiming").is_dir(),
                    reason=f"shared datasets not found at {SHARED} (set REACHPLAN_SHARED_DATA)")
def test_tutorial_code_blocks_run(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", TUTORIAL.read_text(), flags=re.S)
    assert len(blocks) >= 6
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("REACHPLAN_SHARED_DATA", str(SHARED))
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(TUTORIAL), "exec"), namespace)  # noqa: S102
    assert (tmp_path / "tathum_trial_1_beta.png").exists()
    assert namespace["summary"].loc["beta", "best_bic"] >= 30
