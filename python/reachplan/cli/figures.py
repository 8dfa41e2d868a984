"""``reachplan figures``: regenerate the paper's figures and Table I into a folder."""

from __future__ import annotations

import argparse
import sys
import textwrap
import time
from pathlib import Path

from .options import CommandError

__all__ = ["add_figures_command", "run_figures"]


def add_figures_command(commands):
    """Add the ``figures`` parser to an argparse subparsers object and return it."""
    from ..figures import IMAGE_FORMATS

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
    figures.set_defaults(run=run_figures)
    return figures


def run_figures(args) -> int:
    """Run ``reachplan figures``; returns the exit status."""
    import matplotlib

    matplotlib.use("Agg")
    from ..figures import FIGURES, generate, item_names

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

