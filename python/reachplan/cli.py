"""The ``reachplan`` command line: ``plan`` and ``figures`` (later issues add ``fit``).

The CLI only calls the public API. Every subcommand is one ``_add_<name>_parser`` function
(in :data:`SUBCOMMANDS`) that builds its parser and sets the function that runs it.
``reachplan plan`` takes its model from :data:`MODELS`: adding a model means adding one
:class:`PlanModel` entry (and its options to :data:`PLAN_OPTIONS` if it needs new ones).

Errors (reachplan exceptions, bad option values, unwritable files) become a one-line message
``reachplan <command>: error: ...`` on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from .exceptions import ReachplanError

__all__ = ["main", "build_parser", "MODELS", "PLAN_OPTIONS", "SUBCOMMANDS", "PlanModel",
           "EXIT_USAGE"]

EXIT_USAGE = 2
"""Exit status of a bad invocation or a reachplan error (argparse's convention)."""


class CommandError(Exception):
    """A user error detected by the CLI itself (the message is shown as is)."""


# ------------------------------------------------------------------------------ option types
def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def _boundary_token(text: str):
    """Natural/weighted boundary entries (Sec. III): ``natural``, ``TARGET~WEIGHT`` (physical
    weight) or ``TARGET~wbar=WBAR`` (normalised weight); None for anything else. 1-D targets
    only (the weight applies to every axis)."""
    token = text.strip()
    if token == "natural":
        from .boundary import natural

        return natural
    if "~" not in token:
        return None
    from .boundary import weighted

    target, _, weight = token.partition("~")
    try:
        if weight.startswith("wbar="):
            return weighted(float(target), normalized_weight=float(weight[len("wbar="):]))
        return weighted(float(target), float(weight))
    except ValueError as error:  # float() or the weight check
        raise argparse.ArgumentTypeError(
            f"expected TARGET~WEIGHT or TARGET~wbar=WBAR, got {text!r} ({error})") from None


def _vector(text: str):
    """A position-like option: ``0.3`` (1-D) or comma-separated axes ``0,0.1,0.3``; for
    boundary entries also ``natural``, ``TARGET~WEIGHT`` or ``TARGET~wbar=WBAR``."""
    entry = _boundary_token(text)
    if entry is not None:
        return entry
    parts = [part.strip() for part in text.split(",")]
    try:
        values = [float(part) for part in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number or comma-separated numbers (one per axis), got {text!r}"
        ) from None
    return values[0] if len(values) == 1 else values


def _order(text: str):
    """An order: an integer (``3``) or a real number (``3.5``)."""
    value = _number(text)
    return int(value) if value.is_integer() else value


# ------------------------------------------------------------------------------ plan models
@dataclass(frozen=True)
class PlanModel:
    """A model of ``reachplan plan --model``.

    Attributes
    ----------
    build : callable
        ``build(options) -> Trajectory``; ``options`` maps option names (the argparse
        ``dest``, e.g. ``"start_time"``) to values, with the model's defaults filled in.
    options : tuple of str
        Names of the :data:`PLAN_OPTIONS` this model reads (others are rejected).
    defaults : dict
        Values of those options when they are not given.
    help : str
        One line for ``--help``.
    """

    build: Callable[[dict], object]
    options: Tuple[str, ...]
    defaults: Dict[str, object]
    help: str


_MOVEMENT = ("start", "end", "duration", "start_time")
_MOVEMENT_DEFAULTS = {"start": 0.0, "end": 0.3, "duration": 0.5, "start_time": 0.0}


def _build_minimum_effort(o: dict):
    from . import minimum_effort

    return minimum_effort(o["start"], o["end"], o["duration"], order=o["order"],
                          initial=o["initial"], final=o["final"], start_time=o["start_time"])


def _build_minimum_jerk(o: dict):
    from . import minimum_jerk

    return minimum_jerk(o["start"], o["end"], o["duration"], initial=o["initial"],
                        final=o["final"], start_time=o["start_time"])


def _build_beta_profile(o: dict):
    from . import beta_profile

    return beta_profile(o["start"], o["end"], o["duration"], a=o["a"], b=o["b"],
                        start_time=o["start_time"])


def _build_minimum_time(o: dict):
    from . import minimum_time

    if o["max_control"] is not None:  # the bound; else the smallest bound for --duration
        return minimum_time(o["start"], o["end"], order=o["order"],
                            max_control=o["max_control"], start_time=o["start_time"])
    return minimum_time(o["start"], o["end"], order=o["order"], duration=o["duration"],
                        start_time=o["start_time"])


def _build_bounded_effort(o: dict):
    from . import bounded_effort

    if o["max_control"] is None:
        raise CommandError("--model bounded_effort needs --max-control (the bound on |x^(n)|)")
    return bounded_effort(o["start"], o["end"], o["duration"], order=o["order"],
                          cost_order=o["cost_order"], max_control=o["max_control"],
                          start_time=o["start_time"], intervals=o["intervals"])


MODELS: Dict[str, PlanModel] = {
    "minimum_jerk": PlanModel(
        _build_minimum_jerk, _MOVEMENT + ("initial", "final"),
        dict(_MOVEMENT_DEFAULTS, initial=None, final=None),
        "minimum jerk (Flash and Hogan; minimum effort of order 3)"),
    "minimum_effort": PlanModel(
        _build_minimum_effort, _MOVEMENT + ("order", "initial", "final"),
        dict(_MOVEMENT_DEFAULTS, order=3, initial=None, final=None),
        "minimum effort of order n (--order; eq. 16, or eq. 5 with --initial/--final)"),
    "beta_profile": PlanModel(
        _build_beta_profile, _MOVEMENT + ("a", "b"),
        dict(_MOVEMENT_DEFAULTS, a=2.0, b=4.0),
        "asymmetric Beta profile I(a, b) (eq. 17; --a, --b)"),
    "minimum_time": PlanModel(
        _build_minimum_time, ("start", "end", "duration", "start_time", "order", "max_control"),
        dict(_MOVEMENT_DEFAULTS, order=3, max_control=None),
        "minimum time of order n with |x^(n)| <= --max-control (eq. 42-43), or the smallest "
        "bound for --duration"),
    "bounded_effort": PlanModel(
        _build_bounded_effort, _MOVEMENT + ("order", "cost_order", "max_control", "intervals"),
        dict(_MOVEMENT_DEFAULTS, order=3, cost_order=None, max_control=None, intervals=1000),
        "minimum of int (x^(m))^2 with |x^(n)| <= --max-control (Sec. IV comment 3; "
        "--cost-order m)"),
}
"""``reachplan plan --model NAME`` -> :class:`PlanModel`."""

PLAN_OPTIONS: List[Tuple[Tuple[str, ...], dict]] = [
    (("--start",), dict(type=_vector, metavar="X",
                        help="start position, a number or comma-separated axes, e.g. 0,0 "
                             "(write --start=-0.1,0 for a leading minus) (default 0)")),
    (("--end",), dict(type=_vector, metavar="X",
                      help="end position, like --start (default 0.3)")),
    (("--duration",), dict(type=_number, metavar="T", help="movement time in s (default 0.5)")),
    (("--start-time",), dict(type=_number, metavar="T0", help="start time in s (default 0)")),
    (("--order",), dict(type=_order, metavar="N",
                        help="minimum_effort: order n, an integer >= 1 (3 minimum jerk, "
                             "4 minimum snap) or a real number >= 1 (default 3)")),
    (("--initial",), dict(type=_vector, action="append", metavar="V",
                          help="minimum_effort/minimum_jerk: a time derivative at the start; "
                               "repeat for velocity, acceleration, ... (m/s, m/s^2, ...), "
                               "comma-separated axes; omitted ones are 0")),
    (("--final",), dict(type=_vector, action="append", metavar="V",
                        help="like --initial, at the end")),
    (("--a",), dict(type=_number, metavar="A",
                    help="beta_profile: shape a >= 1 (boundary conditions at the start) "
                         "(default 2)")),
    (("--b",), dict(type=_number, metavar="B",
                    help="beta_profile: shape b >= 1 (boundary conditions at the end) "
                         "(default 4)")),
    (("--max-control",), dict(type=_vector, metavar="U",
                              help="minimum_time/bounded_effort: bound on |x^(n)| in m/s^n, a "
                                   "number or one per axis; minimum_time without it takes the "
                                   "smallest bound for --duration")),
    (("--cost-order",), dict(type=int, metavar="M",
                             help="bounded_effort: order m < n of the minimised derivative "
                                  "(default n-1)")),
    (("--intervals",), dict(type=int, metavar="K",
                            help="bounded_effort: zero-order-hold control intervals "
                                 "(default 1000)")),
]
"""Options of ``reachplan plan`` that models read: (flags, argparse keyword arguments). Every
one defaults to ``None`` ("not given"); the model's :attr:`PlanModel.defaults` apply then."""

_OUTPUT_FORMATS = ("csv", "json")


def _add_plan_parser(commands) -> None:
    models = "\n".join(f"  {name:<16}{model.help}" for name, model in MODELS.items())
    plan = commands.add_parser(
        "plan", help="plan one movement and write its samples (CSV or JSON)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=textwrap.fill(
            "Plan one movement with a model of the paper and write its samples (time, "
            "position, velocity, ...) at a rate, as CSV (default, to stdout) or JSON; "
            "optionally save a plot.", 79) + "\n\nModels:\n" + models,
        epilog="examples:\n"
               "  reachplan plan                                  # minimum jerk, 0 -> 0.3 m "
               "in 0.5 s, CSV on stdout\n"
               "  reachplan plan --model minimum_effort --order 4 --end 0.25 --duration 0.6 "
               "-o snap.csv\n"
               "  reachplan plan --start 0,0 --end 0.3,0.1 --rate 200 -o reach.json "
               "--plot reach.png\n"
               "  reachplan plan --initial 0.2 --initial 1.5    # start at 0.2 m/s, 1.5 m/s^2\n"
               "  reachplan plan --model beta_profile --a 2 --b 4")
    plan.add_argument("--model", choices=list(MODELS), default="minimum_jerk",
                      help="the model (default: minimum_jerk)")
    for flags, keywords in PLAN_OPTIONS:
        plan.add_argument(*flags, default=None, **keywords)
    plan.add_argument("--rate", type=_number, default=100.0, metavar="HZ",
                      help="sampling rate in Hz; samples run from the start time to the end "
                           "time, which is always the last sample (default 100)")
    plan.add_argument("--max-derivative", type=int, default=3, metavar="K",
                      help="write derivatives 0..K: position, velocity, acceleration, jerk, "
                           "... (default 3)")
    plan.add_argument("-o", "--output", type=Path, default=None, metavar="FILE",
                      help="output file, .csv or .json (default: CSV on stdout)")
    plan.add_argument("--format", choices=_OUTPUT_FORMATS, default=None,
                      help="output format (default: from the --output suffix, else csv)")
    plan.add_argument("--plot", type=Path, default=None, metavar="IMAGE",
                      help="also save position/velocity/acceleration/jerk panels to this "
                           "image (.png, .pdf, .svg)")
    plan.set_defaults(run=_run_plan)
    return plan


def _model_options(args) -> dict:
    model = MODELS[args.model]
    given = {flags[0]: getattr(args, _dest(flags)) for flags, _ in PLAN_OPTIONS}
    unused = [flag for flag, value in given.items()
              if value is not None and _dest((flag,)) not in model.options]
    if unused:
        raise CommandError(f"{', '.join(unused)} not used by --model {args.model} (it reads "
                           f"{', '.join('--' + o.replace('_', '-') for o in model.options)})")
    options = dict(model.defaults)
    for name in model.options:
        value = getattr(args, name)
        if value is not None:
            options[name] = value
    return options


def _dest(flags: Sequence[str]) -> str:
    return flags[0].lstrip("-").replace("-", "_")


def _finite_or_none(value: float):
    return value if math.isfinite(value) else None


def _json_document(trajectory, table, rate: float) -> dict:
    def plain(value):
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        if hasattr(value, "tolist"):
            return value.tolist()
        return value

    return {
        "model": trajectory.model,
        "parameters": {k: plain(v) for k, v in trajectory.parameters.items()},
        "criterion": trajectory.criterion,
        "cost": _finite_or_none(trajectory.cost()),
        "rate": rate,
        "samples": {name: _json_column(table[name]) for name in table.columns},
    }


def _json_column(column) -> list:
    """Values of a column, non-finite ones as ``null`` (JSON has no inf or NaN; a fractional
    profile's derivatives above its order are infinite at the two ends)."""
    import numpy as np

    values = column.to_numpy(dtype=float)
    finite = np.isfinite(values)
    if finite.all():
        return values.tolist()
    return np.where(finite, values, None).tolist()


def _run_plan(args) -> int:
    options = _model_options(args)
    output_format = args.format
    if output_format is None:
        suffix = args.output.suffix.lower().lstrip(".") if args.output is not None else "csv"
        if suffix not in _OUTPUT_FORMATS:
            raise CommandError(f"--output must end in .csv or .json (or give --format), got "
                               f"{str(args.output)!r}")
        output_format = suffix
    for option, path in (("--output", args.output), ("--plot", args.plot)):
        if path is not None and not path.parent.is_dir():
            raise CommandError(f"cannot write {option} {str(path)!r}: the folder "
                               f"{str(path.parent)!r} does not exist")
    if args.plot is not None:
        _check_image_format(args.plot)
    trajectory = MODELS[args.model].build(options)
    table = trajectory.to_dataframe(args.rate, max_derivative=args.max_derivative)
    if output_format == "json":
        text = json.dumps(_json_document(trajectory, table, args.rate), indent=1,
                          allow_nan=False)
    else:
        text = table.to_csv(index=False, lineterminator="\n")
    if args.output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    else:
        _write_text(args.output, text, "--output")
    if args.plot is not None:
        _save_plot(trajectory, args.plot)
    if args.output is not None:
        print(f"reachplan plan: wrote {len(table)} samples of {trajectory!r} to {args.output}",
              file=sys.stderr)
    return 0


def _write_text(path: Path, text: str, option: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        raise CommandError(f"cannot write {option} {str(path)!r}: {error.strerror or error}") \
            from None


def _check_image_format(path: Path) -> None:
    from matplotlib.backend_bases import FigureCanvasBase

    supported = FigureCanvasBase.get_supported_filetypes()
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in supported:
        raise CommandError(f"--plot must end in an image suffix ({', '.join(sorted(supported))})"
                           f", got {str(path)!r}")


def _save_plot(trajectory, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import _default_label

    p = trajectory.parameters
    title = f"{_default_label(trajectory)}: {p['start']} → {p['end']} in {p['duration']:g} s"
    figure = trajectory.plot(title=title)
    try:
        figure.savefig(path, dpi=120)
    except (OSError, ValueError) as error:
        message = getattr(error, "strerror", None) or str(error)
        raise CommandError(f"cannot write --plot {str(path)!r}: {message}") from None
    finally:
        plt.close(figure)


# ------------------------------------------------------------------------------ figures
def _add_figures_parser(commands) -> None:
    from .figures import IMAGE_FORMATS

    figures = commands.add_parser(
        "figures", help="regenerate the paper's figures and Table I",
        description=textwrap.fill(
            "Regenerate the paper's figures (image files) and Table I (CSV and Markdown) "
            "into a folder. One progress line per item goes to stderr.", 79),
        epilog="examples:\n  reachplan figures --output figures/\n"
               "  reachplan figures --only figure1 table1 --format svg\n"
               "  reachplan figures --list",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    figures.add_argument("-o", "--output", type=Path, default=Path("figures"), metavar="DIR",
                         help="output folder, created if missing (default: figures)")
    figures.add_argument("--format", dest="image_format", default="png",
                         choices=IMAGE_FORMATS, help="image format (default: png)")
    figures.add_argument("--only", nargs="+", default=None, metavar="NAME",
                         help="write only these items (see --list)")
    figures.add_argument("--list", action="store_true", help="list the items and exit")
    figures.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    figures.set_defaults(run=_run_figures)
    return figures


def _run_figures(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from .figures import FIGURES, generate, item_names

    available = item_names()
    if args.list:
        for name in available:
            doc = (FIGURES[name].__doc__ or "").strip().splitlines()
            print(f"{name:<24}{doc[0] if doc else ''}")
        return 0
    if args.only is not None:
        unknown = [name for name in args.only if name not in FIGURES]
        if unknown:
            raise CommandError(f"--only: unknown item(s) {', '.join(unknown)} (choose from "
                               f"{', '.join(available)})")
    if args.output.exists() and not args.output.is_dir():
        raise CommandError(f"--output must be a folder, got the file {str(args.output)!r}")
    selected = args.only if args.only is not None else available

    def progress(name, paths, seconds):
        if not args.quiet:
            shown = ", ".join(str(p) for p in paths)
            print(f"reachplan figures: [{done.index(name) + 1}/{len(done)}] {name} -> {shown} "
                  f"({seconds:.1f} s)", file=sys.stderr)

    done = list(selected)
    begin = time.perf_counter()
    try:
        written = generate(args.output, names=selected, image_format=args.image_format,
                           progress=progress)
    except OSError as error:
        raise CommandError(f"cannot write into --output {str(args.output)!r}: "
                           f"{error.strerror or error}") from None
    if not args.quiet:
        print(f"reachplan figures: wrote {len(written)} files to {args.output} "
              f"({time.perf_counter() - begin:.1f} s)", file=sys.stderr)
    return 0


# ------------------------------------------------------------------------------ main
def _add_fit_parser(commands):
    from .cli_fit import add_fit_command

    return add_fit_command(commands)


SUBCOMMANDS: Dict[str, Callable] = {
    "plan": _add_plan_parser,
    "figures": _add_figures_parser,
    "fit": _add_fit_parser,
}
"""Subcommand name -> function(subparsers) adding its parser (with ``run`` set to the
function running it, ``run(args) -> exit status``) and returning it."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (no usage dump)."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``reachplan`` argument parser with every subcommand of :data:`SUBCOMMANDS`."""
    from . import __version__

    parser = _Parser(
        prog="reachplan",
        description="Plan human-like reaching movements with the models of Svinin, Yamamoto "
                    "and Goncharenko, 'Simple Models in Trajectory Planning of Human-Like "
                    "Reaching Movements', and regenerate the paper's figures.",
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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
