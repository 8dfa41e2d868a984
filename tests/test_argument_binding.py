"""The compiled planning entry points parse their arguments themselves
(crates/reachplan-python/src/fastcall.rs). Reference: CPython's own binding of a Python
function with the documented signature. Every call shape of up to four positional and four
keyword arguments (known, unknown, and names built at run time, which are not interned) binds
as that function binds, or fails with the same TypeError and message."""

import itertools

import pytest

import reachplan as rp
from reachplan.exceptions import ReachplanError
from reachplan.minimum_effort import _minimum_effort, _minimum_jerk
from reachplan.minimum_time import _minimum_time


def minimum_time(start, end, *, order=3, max_control=None, duration=None, start_time=0.0):
    """The documented signature of reachplan.minimum_time."""


def minimum_effort(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0):
    """The documented signature of reachplan.minimum_effort."""


def minimum_jerk(start, end, duration, *, initial=None, final=None, start_time=0.0):
    """The documented signature of reachplan.minimum_jerk."""


# (compiled entry, signature reference, validating implementation, positional values,
#  keyword values, names that are no parameter)
PLANNERS = {
    "minimum_time": (rp.minimum_time, minimum_time, _minimum_time, [0.0, 0.3, 3, 40.0],
                     {"start": 0.0, "end": 0.3, "order": 3, "max_control": 40.0,
                      "duration": None, "start_time": 0.0}, ("bound", "t0")),
    "minimum_effort": (rp.minimum_effort, minimum_effort, _minimum_effort, [0.0, 0.3, 0.5, 4],
                       {"start": 0.0, "end": 0.3, "duration": 0.5, "order": 4,
                        "initial": [0.1], "final": None, "start_time": 1.0}, ("jerk",)),
    "minimum_jerk": (rp.minimum_jerk, minimum_jerk, _minimum_jerk, [0.0, 0.3, 0.5, 4],
                     {"start": 0.0, "end": 0.3, "duration": 0.5, "initial": None,
                      "final": [0.2, 0.0], "start_time": 1.0}, ("order", "t0")),
}


def call_shapes(names):
    return [(positional, keywords, dynamic)
            for positional in range(5)
            for size in range(5)
            for keywords in itertools.combinations(names, size)
            for dynamic in (False, True)]


def outcome(function, args, kwargs):
    """("bound", result) or (exception type, message or argument)."""
    try:
        return "bound", function(*args, **kwargs)
    except ReachplanError as error:
        return type(error), error.argument
    except TypeError as error:
        return TypeError, str(error)


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_argument_binding_is_pythons(name):
    entry, reference, implementation, positional_values, values, unknown = PLANNERS[name]
    names = tuple(values) + unknown
    seen = set()
    for positional, keywords, dynamic in call_shapes(names):
        args = positional_values[:positional]
        # "".join(list(name)) makes a new, not interned, string of the same name.
        kwargs = {("".join(list(key)) if dynamic else key): values.get(key, 1.0)
                  for key in keywords}
        shape = (positional, keywords, dynamic)
        expected = outcome(reference, args, kwargs)
        got = outcome(entry, args, kwargs)
        if expected[0] is TypeError:
            assert got == expected, shape
            seen.update(kind for kind in ("missing", "takes", "unexpected", "multiple")
                        if kind in expected[1])
            continue
        # Bound: the outcome of the validating implementation (a trajectory, or the same
        # documented error, e.g. neither max_control nor duration given).
        want = outcome(implementation, args, kwargs)
        if want[0] == "bound":
            assert got[0] == "bound", (shape, got)
            assert dict(got[1].parameters) == dict(want[1].parameters), shape
            assert type(got[1]) is type(want[1]), shape
        else:
            assert got == want, shape
        seen.add("bound")
    # Every kind of binding failure occurred.
    assert seen == {"missing", "takes", "unexpected", "multiple", "bound"}, seen


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_signature_and_docstring(name):
    import inspect

    entry, reference = PLANNERS[name][:2]
    assert inspect.signature(entry) == inspect.signature(reference)
    assert entry.__name__ == name
    assert "Parameters" in entry.__doc__ and not entry.__doc__.startswith(name + "(")
