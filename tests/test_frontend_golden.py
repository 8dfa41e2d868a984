"""The golden values of the C and JavaScript test suites are what the Python package gives today.

tests/reference/frontends.py plans every model with the Python package and writes
tests/reference/frontends.{json,txt}; the front-ends compare their own plans to those files.
If the core's numbers change, these tests fail until the files are regenerated (run the script),
so the front-ends are never checked against stale values.
"""

import importlib.util
import json
from pathlib import Path

import numpy as np

REFERENCE = Path(__file__).resolve().parent / "reference"


def load_recipe():
    spec = importlib.util.spec_from_file_location("frontends_recipe", REFERENCE / "frontends.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def assert_numbers_close(actual, expected, where):
    """The front-ends' tolerance: 1e-15 relative, with a floor of 1e-15 times the largest
    magnitude among the expected numbers (for values near zero)."""
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, where
    floor = 1e-15 * np.max(np.abs(expected), initial=0.0)
    error = np.abs(actual - expected)
    assert np.all(error <= 1e-15 * np.abs(expected) + floor), where


def test_committed_golden_files_are_current():
    json_text, token_text = load_recipe().build()
    today = json.loads(json_text)["cases"]
    committed = json.loads((REFERENCE / "frontends.json").read_text())["cases"]
    assert [case["name"] for case in committed] == [case["name"] for case in today]
    for old, new in zip(committed, today):
        assert old["arguments"] == new["arguments"], old["name"]
        assert old["lists"].keys() == new["lists"].keys(), old["name"]
        for key in ("duration", "cost"):
            if old[key] is None or new[key] is None:
                assert old[key] is new[key], (old["name"], key)
            else:
                assert_numbers_close(new[key], old[key], (old["name"], key))
        for key in old["lists"]:
            assert_numbers_close(new["lists"][key], old["lists"][key], (old["name"], key))
        assert_numbers_close(new["times"], old["times"], (old["name"], "times"))
        for nu in old["values"]:
            assert_numbers_close(new["values"][nu], old["values"][nu], (old["name"], nu))
    # The token file is the same records in the other form.
    assert (REFERENCE / "frontends.txt").read_text() == load_recipe().as_text(committed)


def test_golden_values_meet_their_boundary_conditions():
    # An independent sanity check of the recorded samples: inside each plan the first and the
    # last in-range samples are the start and end positions given in the call.
    cases = json.loads((REFERENCE / "frontends.json").read_text())["cases"]
    assert len(cases) >= 15
    for case in cases:
        arguments = case["arguments"]
        dims = case["dims"]
        positions = np.asarray(case["values"]["0"]).reshape(-1, dims)
        start = np.broadcast_to(np.asarray(arguments["start"], dtype=float), (dims,))
        end = arguments.get("end", arguments.get("second_target"))
        end = np.broadcast_to(np.asarray(end, dtype=float), (dims,))
        np.testing.assert_allclose(positions[0], start, rtol=0, atol=1e-15)
        np.testing.assert_allclose(positions[1], start, rtol=0, atol=1e-15)
        np.testing.assert_allclose(positions[-1], end, rtol=0, atol=1e-15)
