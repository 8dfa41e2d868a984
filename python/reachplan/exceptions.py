"""Exceptions raised by reachplan, all in one place.

Every error message names the argument, the requirement and the value received. Each class
subclasses the matching built-in, so ``except ValueError`` keeps working::

    ReachplanError                      base of everything reachplan raises
    ├── InvalidArgumentError            (ValueError) an argument breaks its requirement
    │   ├── IllPosedProblemError        the boundary conditions leave the optimum non-unique
    │   ├── IllConditionedError         float64 cannot meet the accuracy contract here
    │   ├── InfeasibleError             no trajectory satisfies the constraints
    │   ├── TooLargeError               the request exceeds a documented size limit
    │   └── DataError                   a recording cannot be read or used
    ├── ArgumentTypeError               (TypeError) an argument has the wrong type
    └── InternalError                   (RuntimeError) a bug in reachplan: please report it
"""

from __future__ import annotations

__all__ = [
    "ReachplanError",
    "InvalidArgumentError",
    "IllPosedProblemError",
    "IllConditionedError",
    "InfeasibleError",
    "TooLargeError",
    "DataError",
    "ArgumentTypeError",
    "InternalError",
]


class ReachplanError(Exception):
    """Base class of every exception raised by reachplan.

    Attributes
    ----------
    argument : str or None
        The name of the offending argument, as the public API spells it.
    """

    def __init__(self, message: str, argument: str | None = None):
        super().__init__(message)
        self.argument = argument


class InvalidArgumentError(ReachplanError, ValueError):
    """An argument violates its documented requirement."""


class IllPosedProblemError(InvalidArgumentError):
    """The boundary conditions do not determine a unique optimal trajectory."""


class IllConditionedError(InvalidArgumentError):
    """The problem is well posed, but float64 cannot meet the documented accuracy."""


class InfeasibleError(InvalidArgumentError):
    """No trajectory satisfies the constraints (e.g. a duration below the minimum time)."""


class TooLargeError(InvalidArgumentError):
    """The request would exceed a documented size limit (samples, plans, memory)."""


class DataError(InvalidArgumentError):
    """A recording cannot be read, or holds no usable movement."""


class ArgumentTypeError(ReachplanError, TypeError):
    """An argument has the wrong type."""


class InternalError(ReachplanError, RuntimeError):
    """An internal failure of reachplan (a bug); please report it."""
