"""Recipe of tests/reference/frontends.{json,txt}: golden values shared by every front-end.

The C library, the WebAssembly package and the explorer page call the same core functions as the
Python package, so they must reproduce its numbers. This script plans every model with the
Python package and records, per case, the call (model and keyword arguments), the duration, the
cost, the switch or via times where the model has them, and the samples x^(nu)(t) for
nu = 0..3 at fixed times (including times before the start and after the end). The front-ends'
test suites plan the same calls and compare to 1e-15 relative (with an absolute floor of 1e-15
times the largest magnitude of that derivative over the case's samples, for samples near zero).
tests/test_frontend_golden.py checks that the committed files are what this script writes today.

Two files with the same content:
- frontends.json: for JavaScript (and Python);
- frontends.txt: one token stream for C's fscanf, block per case:
      case <name> <model>
      arg <key> <count> v1 ... vcount      (numbers; a list is flattened row-major)
      karg <key> <word>                    (a word-valued argument: natural)
      dims <d>
      duration <x>
      cost <x>
      list <key> <count> v1 ...            (switch_times, via_times, ...)
      times <count> t1 ...
      values <nu> <count*d> v...           (row-major: time, then axis), for nu = 0..3
      end
Run:
    python tests/reference/frontends.py
"""

import json
import math
from pathlib import Path

import numpy as np

import reachplan as rp

HERE = Path(__file__).resolve().parent
ORDERS_OF_DERIVATIVE = (0, 1, 2, 3)

# (name, model, keyword arguments) — the arguments exactly as each front-end passes them, with
# boundary conditions as lists of numbers (natural conditions as the word "natural" and weighted
# ones as {"target", "normalized_weight"}).
CASES = [
    ("minimum_jerk", "minimum_effort", {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3}),
    ("minimum_snap_3d", "minimum_effort",
     {"start": [0.0, 0.0, 0.0], "end": [0.1, 0.2, 0.3], "duration": 0.8, "order": 4}),
    ("order_5_shifted", "minimum_effort",
     {"start": -0.2, "end": 0.4, "duration": 1.5, "order": 5, "start_time": 0.25}),
    ("fractional_3_5", "minimum_effort", {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3.5}),
    ("fractional_4_25", "minimum_effort", {"start": 0.1, "end": -0.2, "duration": 0.7, "order": 4.25}),
    ("boundary_states", "minimum_effort",
     {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3,
      "initial": [0.4, -2.0], "final": [0.1, 1.0]}),
    ("natural_final", "minimum_effort",
     {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3,
      "initial": [0.0, 0.0], "final": [0.0, "natural"]}),
    ("weighted_both", "minimum_effort",
     {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 3,
      "initial": [0.0, {"target": 0.0, "normalized_weight": 12.0}],
      "final": [0.0, {"target": 0.0, "normalized_weight": 12.0}]}),
    ("via_optimal_times_2d", "minimum_effort",
     {"start": [0.0, 0.0], "end": [0.3, 0.0], "duration": 0.8, "order": 3,
      "via": [[0.15, 0.1]]}),
    ("via_given_times_2d", "minimum_effort",
     {"start": [0.0, 0.0], "end": [0.3, 0.0], "duration": 0.8, "order": 3,
      "via": [[0.1, 0.1], [0.2, -0.05]], "via_times": [0.3, 0.55]}),
    ("beta_3_5_4", "beta_profile", {"start": 0.0, "end": 0.3, "duration": 0.5, "a": 3.5, "b": 4.0}),
    ("beta_3_3_3d", "beta_profile",
     {"start": [0.0, 0.1, 0.2], "end": [0.2, 0.0, 0.5], "duration": 0.6, "a": 3.0, "b": 3.0}),
    ("minimum_time_order_3", "minimum_time",
     {"start": 0.0, "end": 0.3, "order": 3, "max_control": 40.0}),
    ("minimum_time_order_2", "minimum_time",
     {"start": 0.2, "end": -0.1, "order": 2, "max_control": 5.0}),
    ("minimum_time_order_4_duration", "minimum_time",
     {"start": 0.0, "end": 0.3, "order": 4, "duration": 0.6}),
    ("bounded_effort_order_3", "bounded_effort",
     {"start": 0.0, "end": 0.3, "duration": 0.75, "order": 3, "max_control": 40.0}),
    ("bounded_effort_order_2", "bounded_effort",
     {"start": 0.0, "end": 0.3, "duration": 1.0, "order": 2, "max_control": 2.0}),
    ("target_jump", "target_jump",
     {"start": 0.0, "first_target": 0.2, "second_target": 0.3, "duration": 0.5,
      "jump_time": 0.1, "delay": 0.1}),
]


def python_condition(value):
    """One boundary-condition entry in the Python package's form."""
    if value == "natural":
        return rp.natural
    if isinstance(value, dict):
        return rp.weighted(value["target"], normalized_weight=value["normalized_weight"])
    return value


def plan(model, arguments):
    """The trajectory of one case, planned by the Python package."""
    given = dict(arguments)
    for side in ("initial", "final"):
        if side in given:
            given[side] = [python_condition(entry) for entry in given[side]]
    if model == "minimum_effort":
        start, end, duration = given.pop("start"), given.pop("end"), given.pop("duration")
        return rp.minimum_effort(start, end, duration, **given)
    if model == "beta_profile":
        start, end, duration = given.pop("start"), given.pop("end"), given.pop("duration")
        return rp.beta_profile(start, end, duration, **given)
    if model == "minimum_time":
        start, end = given.pop("start"), given.pop("end")
        return rp.minimum_time(start, end, **given)
    if model == "bounded_effort":
        start, end, duration = given.pop("start"), given.pop("end"), given.pop("duration")
        return rp.bounded_effort(start, end, duration, **given)
    if model == "target_jump":
        return rp.target_jump(given.pop("start"), given.pop("first_target"),
                              given.pop("second_target"), given.pop("duration"),
                              given.pop("jump_time"), **given)
    raise ValueError(f"unknown model {model!r}")


def sample_times(trajectory):
    """Eleven times: one before the start, nine inside (ends included), one after the end."""
    start, end = trajectory.start_time, trajectory.end_time
    inside = start + (end - start) * np.linspace(0.0, 1.0, 9)
    return np.concatenate([[start - 0.1], inside, [end + 0.1]])


def golden_case(name, model, arguments):
    """The record of one case."""
    trajectory = plan(model, arguments)
    times = sample_times(trajectory)
    record = {
        "name": name,
        "model": model,
        "arguments": arguments,
        "dims": int(trajectory.dims),
        "duration": float(trajectory.duration),
        # The cost of a superposition is not defined (NaN): null in JSON, nan in the text.
        "cost": None if math.isnan(trajectory.cost()) else float(trajectory.cost()),
        "times": times.tolist(),
        "values": {},
        "lists": {},
    }
    for key in ("switch_times", "via_times"):
        value = getattr(trajectory, key, None)
        if value is not None:
            record["lists"][key] = np.asarray(value, dtype=float).ravel().tolist()
    for nu in ORDERS_OF_DERIVATIVE:
        samples = np.asarray(trajectory(times, nu=nu), dtype=float).reshape(len(times), -1)
        record["values"][str(nu)] = samples.ravel().tolist()
    return record


def flatten(value):
    """A number or nested list of numbers as a flat list of floats."""
    return np.asarray(value, dtype=float).ravel().tolist()


def number(x):
    """Shortest round-trip text of a float."""
    return repr(float(x))


def as_text(records):
    """The token-stream form of the records (see the module docstring)."""
    lines = []
    for record in records:
        lines.append(f"case {record['name']} {record['model']}")
        for key, value in record["arguments"].items():
            if key in ("initial", "final"):
                # One line per entry: a number, natural, or weighted target and weight.
                for index, entry in enumerate(value):
                    if entry == "natural":
                        lines.append(f"karg {key}_{index} natural")
                    elif isinstance(entry, dict):
                        lines.append(f"arg {key}_{index}_weighted 2 {number(entry['target'])} "
                                     f"{number(entry['normalized_weight'])}")
                    else:
                        lines.append(f"arg {key}_{index} 1 {number(entry)}")
                continue
            values = flatten(value)
            lines.append(f"arg {key} {len(values)} " + " ".join(number(v) for v in values))
        lines.append(f"dims {record['dims']}")
        lines.append(f"duration {number(record['duration'])}")
        cost = math.nan if record["cost"] is None else record["cost"]
        lines.append(f"cost {number(cost)}")
        for key, values in record["lists"].items():
            lines.append(f"list {key} {len(values)} " + " ".join(number(v) for v in values))
        lines.append(f"times {len(record['times'])} " + " ".join(number(v) for v in record["times"]))
        for nu, values in record["values"].items():
            lines.append(f"values {nu} {len(values)} " + " ".join(number(v) for v in values))
        lines.append("end")
    return "\n".join(lines) + "\n"


def build():
    """(json text, token text) of every case."""
    records = [golden_case(*case) for case in CASES]
    for record in records:
        for values in record["values"].values():
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f"case {record['name']}: non-finite sample")
    return json.dumps({"cases": records}, indent=1, allow_nan=False) + "\n", as_text(records)


def main():
    json_text, token_text = build()
    (HERE / "frontends.json").write_text(json_text)
    (HERE / "frontends.txt").write_text(token_text)


if __name__ == "__main__":
    main()
