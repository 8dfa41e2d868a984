"""The ``reachplan`` argument parser and :func:`main`: every subcommand of :data:`SUBCOMMANDS`,
errors as one line on stderr with exit status 2, never a traceback."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Callable, Dict, List, Optional

from ..exceptions import ReachplanError
from .figures import add_figures_command
from .fit import add_fit_command
from .options import CommandError
from .plan import add_plan_command

__all__ = ["main", "build_parser", "SUBCOMMANDS", "EXIT_USAGE"]

EXIT_USAGE = 2
"""Exit status of a bad invocation or a reachplan error (argparse's convention)."""

SUBCOMMANDS: Dict[str, Callable] = {
    "plan": add_plan_command,
    "fit": add_fit_command,
    "figures": add_figures_command,
}
"""Subcommand name -> function(subparsers) adding its parser (with ``run`` set to the
function running it, ``run(args) -> exit status``) and returning it."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (no usage dump)."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``reachplan`` argument parser with every subcommand of :data:`SUBCOMMANDS`."""
    from .. import __version__

    parser = _Parser(
        prog="reachplan",
        description="Plan human-like reaching movements with the models of Svinin, Yamamoto "
                    "and Goncharenko, 'Simple Models in Trajectory Planning of Human-Like "
                    "Reaching Movements', fit them to recorded movements, and regenerate the "
                    "paper's figures.",
        epilog="Run 'reachplan COMMAND --help' for the options of a command.")
    parser.add_argument("--version", action="version", version=f"reachplan {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True
    parser.subcommand_parsers = {name: add(commands) for name, add in SUBCOMMANDS.items()}
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); returns the exit
    status (0 success, 2 usage or input error, 1 internal error). Never raises SystemExit."""
    parser = build_parser()
    try:
        args, extra = parser.parse_known_args(argv)
        if extra:   # reported by the subcommand, so the message names it
            parser.subcommand_parsers[args.command].error(
                f"unrecognized arguments: {' '.join(extra)}")
    except SystemExit as stop:  # --help, --version, usage errors (already printed)
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    prog = f"reachplan {args.command}"
    try:
        return args.run(args)
    except (ReachplanError, CommandError) as error:
        print(f"{prog}: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        # The reader went away (``reachplan plan | head``): not an error of ours.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):
            pass
        return 0
    except OSError as error:
        print(f"{prog}: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # a bug: still no traceback, but say so
        print(f"{prog}: internal error: {type(error).__name__}: {_one_line(error)} "
              f"(please report this)", file=sys.stderr)
        return 1


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__
