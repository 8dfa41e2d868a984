"""``reachplan fit``: read recordings, segment, fit and compare models, write a table.

    reachplan fit FILES... --models minimum_jerk beta_profile --output results.csv --plots DIR

Reading, preprocessing and segmentation options mirror :func:`reachplan.read_recordings`,
:func:`reachplan.preprocess` and :func:`reachplan.segment_movements`. A file or trial that
cannot be used becomes a row with ``status = failed`` and its reason; the run goes on. A
summary over movements (:func:`reachplan.summarize`) is printed at the end.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_fit_command"]

_MODELS = ("minimum_jerk", "minimum_effort", "beta_profile", "weighted", "minimum_time")


def _column(text: str):
    text = text.strip()
    return int(text) if text.lstrip("-").isdigit() else text


def _columns(text: str):
    """``x,y,z`` or ``2,3,4`` -> list of names or indices."""
    return [_column(c) for c in text.split(",") if c.strip()]


def _markers(text: str):
    """``ix,iy,iz;tx,ty,tz`` -> markers averaged into one point."""
    return [_columns(group) for group in text.split(";") if group.strip()]


def _unit(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _cutoff(text: str):
    return None if text.lower() in ("none", "off", "0") else float(text)


def _fixed(text: str):
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number after '=', got {text!r}") from None
    return name.strip(), int(number) if number.is_integer() and name.strip() == "order" \
        and "." not in value else number


def add_fit_command(commands) -> None:
    """Register the ``fit`` subcommand on an argparse subparsers object."""
    fit = commands.add_parser(
        "fit", help="fit and compare models on recorded movements",
        description="Read recordings, segment them, fit one or several models to each "
                    "movement and write one row per (movement, model).")
    fit.add_argument("files", nargs="+", type=Path, metavar="FILE",
                     help="recordings (CSV/TSV/text or C3D; a folder reads every file in it)")
    fit.add_argument("--models", nargs="+",
                     default=["minimum_jerk", "minimum_effort", "beta_profile"],
                     choices=_MODELS, metavar="MODEL",
                     help=f"models to fit ({', '.join(_MODELS)}); default minimum_jerk "
                          "minimum_effort beta_profile")
    fit.add_argument("--output", "-o", type=Path, default=None,
                     help="results table, .csv (default: not written)")
    fit.add_argument("--plots", type=Path, default=None, metavar="DIR",
                     help="write a data-vs-fit figure per movement and model into DIR")
    reading = fit.add_argument_group("reading")
    reading.add_argument("--preset", choices=["tathum", "kinesis"], default=None,
                         help="reading options of a known dataset")
    reading.add_argument("--format", choices=["csv", "c3d"], default=None)
    reading.add_argument("--sep", default=None, help="column separator (default: sniffed)")
    reading.add_argument("--time-column", type=_column, default=None,
                         help="time column, name or 0-based index")
    reading.add_argument("--position-columns", type=_columns, default=None,
                         help="position columns, e.g. x,y,z or 2,3,4")
    reading.add_argument("--markers", type=_markers, default=None,
                         help="markers averaged into one point: ix,iy,iz;tx,ty,tz")
    reading.add_argument("--trial-column", type=_column, default=None,
                         help="trial id column of a long-format table")
    reading.add_argument("--time-unit", type=_unit, default=None,
                         help="unit of the time column: s, ms or seconds per count")
    reading.add_argument("--length-unit", type=_unit, default=None,
                         help="unit of the positions: m, cm, mm, ... (converted to m)")
    reading.add_argument("--missing-sentinel", type=float, default=None,
                         help="coordinate value coding a missing sample (e.g. 0)")
    prep = fit.add_argument_group("preprocessing")
    prep.add_argument("--rate", type=float, default=None, help="resampling rate, Hz")
    prep.add_argument("--cutoff", type=_cutoff, default=10.0,
                      help="low-pass cutoff, Hz, or 'none' (default 10)")
    prep.add_argument("--filter-order", type=int, default=2,
                      help="Butterworth order per pass (default 2)")
    prep.add_argument("--max-gap", type=float, default=0.05,
                      help="longest gap interpolated, s (default 0.05)")
    prep.add_argument("--differentiation", choices=["central", "savgol"], default="central")
    seg = fit.add_argument_group("segmentation")
    seg.add_argument("--threshold", type=float, default=0.05,
                     help="onset/offset speed threshold, fraction of peak (default 0.05)")
    seg.add_argument("--min-duration", type=float, default=0.1,
                     help="shortest movement, s (default 0.1)")
    seg.add_argument("--dwell", type=float, default=0.0,
                     help="time below threshold that ends a movement, s (default 0)")
    seg.add_argument("--min-peak-speed", type=float, default=None, help="m/s")
    options = fit.add_argument_group("fitting")
    options.add_argument("--segment", default="largest",
                         help="which movement of each recording: 'largest' or an index")
    options.add_argument("--fix", type=_fixed, action="append", default=[], metavar="NAME=VALUE",
                         help="hold a parameter fixed, e.g. --fix order=3.5 (repeatable)")
    options.add_argument("--margin", type=float, default=0.5,
                         help="fit window: segment +- margin * its duration (default 0.5)")
    options.add_argument("--workers", type=int, default=None,
                         help="worker processes (default: all cores)")
    options.add_argument("--no-progress", action="store_true", help="no progress bar")
    fit.set_defaults(run=run_fit)
    return fit


def _read(args):
    from .exceptions import ReachplanError
    from .recordings import read_recordings

    reading = {k: v for k, v in {
        "preset": args.preset, "format": args.format, "sep": args.sep,
        "time_column": args.time_column, "position_columns": args.position_columns,
        "markers": args.markers, "trial_column": args.trial_column,
        "time_unit": args.time_unit, "length_unit": args.length_unit,
        "missing_sentinel": args.missing_sentinel}.items() if v is not None}
    movements, failures = [], []
    paths = []
    for path in args.files:
        paths.extend(sorted(p for p in path.iterdir() if p.is_file()) if path.is_dir() else [path])
    for path in paths:
        errors = []
        try:
            recordings = read_recordings(path, skip_bad_trials=True, errors=errors, **reading)
        except ReachplanError as error:
            failures.append((f"{path.name}", str(error)))
            continue
        failures.extend((f"{Path(source).name}:{trial}", reason) for source, trial, reason in errors)
        for recording in recordings:
            label = path.stem if recording.trial in (None, path.stem) else f"{path.stem}:{recording.trial}"
            movements.append({"trial": label, "time": recording.time,
                              "positions": recording.positions})
    return movements, failures


def run_fit(args) -> int:
    import pandas as pd

    from .exceptions import DataError
    from .fitting.batch import _compare, summarize

    movements, failures = _read(args)
    if not movements:
        reasons = "; ".join(f"{name}: {reason}" for name, reason in failures[:3])
        raise DataError(f"no usable recording in {len(args.files)} file(s)"
                        + (f" ({reasons})" if reasons else ""), "files")
    segment = args.segment
    if segment != "largest":
        try:
            segment = int(segment)
        except ValueError:
            raise DataError(f"--segment must be 'largest' or an integer, got {segment!r}",
                            "segment") from None
    options = dict(segment=segment, fixed=dict(args.fix) or None, margin=args.margin,
                   rate=args.rate, cutoff=args.cutoff, filter_order=args.filter_order,
                   max_gap=args.max_gap, differentiation=args.differentiation,
                   threshold=args.threshold, min_duration=args.min_duration, dwell=args.dwell,
                   min_peak_speed=args.min_peak_speed)
    table, results = _compare(movements, models=args.models, workers=args.workers,
                              progress=not args.no_progress, **options)
    if failures:
        rows = pd.DataFrame([{"movement": name, "model": model, "status": "failed",
                              "reason": reason} for name, reason in failures
                             for model in args.models])
        table = pd.concat([table, rows], ignore_index=True)
    if args.output is not None:
        table.to_csv(args.output, index=False)
    if args.plots is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        args.plots.mkdir(parents=True, exist_ok=True)
        for result in results:
            if result.ok:
                figure = result.plot()
                name = str(result.movement).replace("/", "_").replace(":", "_")
                figure.savefig(args.plots / f"{name}_{result.model}.png", dpi=100)
                plt.close(figure)
    ok = table["status"] == "ok"
    print(f"reachplan fit: {int(ok.sum())} fits of {table['movement'].nunique()} movements "
          f"({int((~ok).sum())} failed)" + (f", results in {args.output}" if args.output else ""))
    if ok.any():
        summary = summarize(table)
        columns = [c for c in ("fitted", "failed", "best_aic", "best_bic", "median_delta_aic",
                               "median_r_squared", "median_duration", "median_order",
                               "median_a", "median_b", "median_normalized_weight")
                   if c in summary]
        with pd.option_context("display.width", 160, "display.max_columns", 20,
                               "display.float_format", "{:.4g}".format):
            print(summary[columns].to_string())
    failed = table[~ok].drop_duplicates("movement")
    for _, row in failed.head(10).iterrows():
        print(f"  failed {row['movement']}: {row['reason']}")
    if len(failed) > 10:
        print(f"  ... and {len(failed) - 10} more failures (see the table)")
    return 0
