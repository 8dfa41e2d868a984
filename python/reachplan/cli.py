"""The ``reachplan`` command line: ``plan`` and ``figures`` (later: ``fit``).

The CLI only calls the public API. Errors of reachplan become a one-line message on stderr and
exit status 2; no traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable, Dict, List, Optional

from .exceptions import ReachplanError

__all__ = ["main", "build_parser", "MODELS"]


def _plan_minimum_effort(args):
    from . import minimum_effort

    return minimum_effort(args.start, args.end, args.duration, order=args.order,
                          initial=args.initial, final=args.final, start_time=args.start_time)


def _plan_minimum_jerk(args):
    from . import minimum_jerk

    return minimum_jerk(args.start, args.end, args.duration, initial=args.initial,
                        final=args.final, start_time=args.start_time)


def _plan_beta(args):
    from . import beta_profile

    return beta_profile(args.start, args.end, args.duration, a=args.a, b=args.b,
                        start_time=args.start_time)


def _plan_minimum_time(args):
    from . import minimum_time

    if args.max_control is not None:  # the bound; else the smallest bound for --duration
        return minimum_time(args.start, args.end, order=args.order, max_control=args.max_control,
                            start_time=args.start_time)
    return minimum_time(args.start, args.end, order=args.order, duration=args.duration,
                        start_time=args.start_time)


def _plan_bounded_effort(args):
    from . import bounded_effort

    return bounded_effort(args.start, args.end, args.duration, order=args.order,
                          cost_order=args.cost_order, max_control=args.max_control,
                          start_time=args.start_time, intervals=args.intervals)


MODELS: Dict[str, Callable] = {
    "minimum_effort": _plan_minimum_effort,
    "minimum_jerk": _plan_minimum_jerk,
    "beta": _plan_beta,
    "minimum_time": _plan_minimum_time,
    "bounded_effort": _plan_bounded_effort,
}
"""Model name of ``reachplan plan --model`` -> function(parsed arguments) -> Trajectory."""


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
            f"expected TARGET~WEIGHT or TARGET~wbar=WBAR, got {text!r} ({error})")


def _position(text: str):
    """A position option: ``0.3`` or ``0,0.1,0.3``; or ``natural`` / ``TARGET~WEIGHT``."""
    entry = _boundary_token(text)
    if entry is not None:
        return entry
    parts = [p for p in text.split(",") if p.strip()]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number or comma-separated numbers, got {text!r}")
    if not values:
        raise argparse.ArgumentTypeError(f"expected a number or comma-separated numbers, got {text!r}")
    return values[0] if len(values) == 1 else values


def _states(text: str):
    """Boundary derivatives: ``v,a,...`` (1-D) or ``v1;v2`` per axis with ``:`` ... kept simple:
    comma-separated entries, one per derivative order; axes separated by ``:``."""
    entries = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        entry = _boundary_token(part)
        if entry is not None:
            entries.append(entry)
            continue
        axes = part.split(":")
        try:
            values = [float(a) for a in axes]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated derivatives (axes separated by ':'; an entry may be "
                f"natural, TARGET~WEIGHT or TARGET~wbar=WBAR), got {text!r}")
        entries.append(values[0] if len(values) == 1 else values)
    return entries


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="reachplan",
        description="Plan and fit human-like reaching movements (Svinin, Yamamoto, Goncharenko).",
    )
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True

    plan = commands.add_parser("plan", help="plan one movement and write its samples",
                               description="Plan one movement; write samples to CSV or JSON.")
    plan.add_argument("--model", choices=sorted(MODELS), default="minimum_jerk",
                      help="model (default: minimum_jerk)")
    plan.add_argument("--start", type=_position, default=0.0,
                      help="start position: a number or comma-separated axes (default 0)")
    plan.add_argument("--end", type=_position, default=0.3,
                      help="end position: a number or comma-separated axes (default 0.3)")
    plan.add_argument("--duration", type=float, default=0.5, help="movement time, s (default 0.5)")
    plan.add_argument("--start-time", type=float, default=0.0, help="start time, s (default 0)")
    plan.add_argument("--order", type=float, default=3,
                      help="order n of minimum_effort (integer or real, default 3)")
    plan.add_argument("--initial", type=_states, default=None,
                      help="initial derivatives 1..n-1, comma-separated (axes split by ':'); "
                           "an entry may be natural, TARGET~WEIGHT or TARGET~wbar=WBAR")
    plan.add_argument("--final", type=_states, default=None,
                      help="final derivatives 1..n-1, comma-separated (axes split by ':'); "
                           "an entry may be natural, TARGET~WEIGHT or TARGET~wbar=WBAR")
    plan.add_argument("--a", type=float, default=3.0, help="Beta shape a (default 3)")
    plan.add_argument("--b", type=float, default=3.0, help="Beta shape b (default 3)")
    plan.add_argument("--max-control", type=_position, default=None,
                      help="minimum_time / bounded_effort: bound on |x^(n)|, m/s^n (a number or "
                           "one per axis); minimum_time without it uses --duration")
    plan.add_argument("--cost-order", type=int, default=None,
                      help="bounded_effort: order m < n of the minimised derivative (default n-1)")
    plan.add_argument("--intervals", type=int, default=1000,
                      help="bounded_effort: zero-order-hold control intervals (default 1000)")
    plan.add_argument("--rate", type=float, default=100.0, help="sampling rate, Hz (default 100)")
    plan.add_argument("--max-derivative", type=int, default=3,
                      help="highest derivative written (default 3, jerk)")
    plan.add_argument("--output", "-o", type=Path, default=None,
                      help="output file, .csv or .json (default: CSV on stdout)")
    plan.add_argument("--plot", type=Path, default=None, help="also save a plot (e.g. plan.png)")
    plan.set_defaults(run=_run_plan)

    figures = commands.add_parser("figures", help="regenerate the paper's figures and tables",
                                  description="Regenerate the paper's figures and Table I.")
    figures.add_argument("--output", "-o", type=Path, default=Path("figures"),
                         help="output folder (default: figures/)")
    figures.add_argument("--format", dest="image_format", default="png",
                         choices=["png", "pdf", "svg"], help="image format (default png)")
    figures.add_argument("--only", nargs="+", default=None, metavar="NAME",
                         help="generate only these (default: all)")
    figures.set_defaults(run=_run_figures)

    from .cli_fit import add_fit_command

    add_fit_command(commands)
    return parser


def _order_argument(value: float):
    return int(value) if float(value).is_integer() else value


def _run_plan(args) -> int:
    args.order = _order_argument(args.order)
    trajectory = MODELS[args.model](args)
    table = trajectory.to_dataframe(args.rate, max_derivative=args.max_derivative)
    if args.output is None:
        table.to_csv(sys.stdout, index=False)
    elif args.output.suffix.lower() == ".json":
        table.to_json(args.output, orient="records", indent=1)
    else:
        table.to_csv(args.output, index=False)
    if args.plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        figure = trajectory.plot()
        figure.savefig(args.plot, dpi=120)
    if args.output is not None:
        print(f"wrote {len(table)} samples of {trajectory!r} to {args.output}", file=sys.stderr)
    return 0


def _run_figures(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from .figures import FIGURES, generate

    from . import figures as _figures  # noqa: F401

    written = generate(args.output, names=args.only, image_format=args.image_format)
    for path in written:
        print(path)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ReachplanError as error:
        print(f"reachplan {args.command}: error: {error}", file=sys.stderr)
        return 2
    except (OSError, ValueError, TypeError) as error:
        print(f"reachplan {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
