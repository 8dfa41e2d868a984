"""The ``reachplan`` command line: ``plan``, ``fit`` and ``figures`` (see ``docs/cli.md``).

The command line only calls the public API. Each subcommand is one module with an
``add_<name>_command(subparsers)`` function, registered in :data:`SUBCOMMANDS`, that builds its
parser and sets the function that runs it:

- :mod:`.plan`: ``reachplan plan`` and its models (:data:`MODELS`, :data:`PLAN_OPTIONS`);
- :mod:`.fit`: ``reachplan fit`` and its models (:data:`FIT_MODELS`);
- :mod:`.figures`: ``reachplan figures``;
- :mod:`.options` (option types, :class:`CommandError`), :mod:`.output` (writing tables by
  suffix) and :mod:`.entry` (the parser and :func:`main`).

Errors (reachplan exceptions, bad option values, unwritable files) become a one-line message
``reachplan <command>: error: ...`` on stderr and exit status 2, never a traceback.
"""

from .entry import EXIT_USAGE, SUBCOMMANDS, build_parser, main
from .fit import DEFAULT_FIT_MODELS, FIT_MODELS
from .options import CommandError
from .output import TABLE_FORMATS
from .plan import MODELS, PLAN_OPTIONS, PlanModel

__all__ = ["main", "build_parser", "MODELS", "PLAN_OPTIONS", "SUBCOMMANDS", "PlanModel",
           "EXIT_USAGE", "FIT_MODELS", "DEFAULT_FIT_MODELS", "TABLE_FORMATS", "CommandError"]
