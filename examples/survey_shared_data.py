"""Run reading, preprocessing and segmentation over every trial of the two public datasets.

Usage::

    python examples/survey_shared_data.py [DATA_FOLDER] [--cutoff 10] [--threshold 0.05]

The folder holds ``tathum_aiming/`` with the TAT-HUM trial files ``par1_trial_<k>.csv``
(anywhere below it) and ``kinesis_rtg/rtgData*.txt``; it defaults to $REACHPLAN_SHARED_DATA,
else to the fixtures shipped in ``tests/data`` (three TAT-HUM trials, three kinesis trials).
The whole datasets: TAT-HUM (github.com/xywang01/TAT-HUM, commit cccfd6de6d20, folder
``demo/demo_data/data_3d/trajectory_data/par1/``, 128 trials) and kinesis
(github.com/ccamp83/kinesis, commit b01db2f74eb2, ``data/rtgData.txt``, 45 trials). For
each dataset it prints how many trials were read, how many have an accepted movement, the
reasons of the others, and the median amplitude, duration, peak speed and Vmax*T/L of the first
accepted movement of each trial (movements under ``--min-amplitude``, default 50 mm, are
rejected: in kinesis_rtg they are adjustments of the grasp). For kinesis_rtg it also counts how
many of these are the reach itself (onset in the first second) rather than the return movement.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import sys
from pathlib import Path

import numpy as np

import reachplan as rp


def shared_data_folder(argument: str | None = None) -> Path:
    if argument:
        return Path(argument)
    if os.environ.get("REACHPLAN_SHARED_DATA"):
        return Path(os.environ["REACHPLAN_SHARED_DATA"])
    return Path(__file__).resolve().parents[1] / "tests" / "data"


def datasets(folder: Path):
    """(name, trials, recordings, read errors) for the two datasets."""
    errors: list = []
    by_trial = {int(re.search(r"(\d+)$", p.stem).group(1)): p
                for p in (folder / "tathum_aiming").rglob("par1_trial_*.csv")}
    tathum = [by_trial[k] for k in sorted(by_trial)]
    recordings = rp.read_recordings(tathum, preset="tathum", skip_bad_trials=True, errors=errors)
    yield "tathum_aiming", len(tathum), recordings, errors
    errors = []
    recordings = [r for path in sorted((folder / "kinesis_rtg").glob("rtgData*.txt"))
                  for r in rp.read_recordings(path, preset="kinesis", skip_bad_trials=True,
                                              errors=errors)]
    yield "kinesis_rtg", len({r.trial for r in recordings}) + len(errors), recordings, errors


def survey(folder: Path, **options):
    """Per dataset: counts, rejection reasons and medians of the main movements."""
    results = {}
    for name, files, recordings, errors in datasets(folder):
        main, reasons, late = [], collections.Counter(), 0
        for error in errors:
            reasons["unreadable: " + error[2].split(": ", 1)[-1]] += 1
        for recording in recordings:
            try:
                _, segments = rp.find_movements(recording, **options)
            except rp.DataError as error:
                reasons[f"unusable: {error}"] += 1
                continue
            chosen = rp.primary_movement(segments, by="first")
            if chosen is None:
                first = max(segments, key=lambda s: s.peak_speed)
                reasons[re.sub(r"[0-9.]+ s", "X s", first.reason)] += 1
            else:
                main.append(chosen)
                late += chosen.onset - recording.time[0] > 1.0
        amplitude = np.array([s.amplitude for s in main])
        duration = np.array([s.duration for s in main])
        peak = np.array([s.peak_speed for s in main])
        results[name] = {
            "trials": files,
            "read": len(recordings),
            "accepted": len(main),
            "late": int(late),
            "reasons": dict(reasons),
            "amplitude": float(np.median(amplitude)) if main else np.nan,
            "duration": float(np.median(duration)) if main else np.nan,
            "peak_speed": float(np.median(peak)) if main else np.nan,
            "vmax_t_over_l": float(np.median(peak * duration / amplitude)) if main else np.nan,
            "peak_time_fraction": float(np.median([(s.peak_time - s.onset) / s.duration for s in main]))
            if main else np.nan,
        }
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?")
    parser.add_argument("--cutoff", type=float, default=10.0)
    parser.add_argument("--threshold", type=float, default=0.05)
    parser.add_argument("--max-gap", type=float, default=0.05)
    parser.add_argument("--min-amplitude", type=float, default=0.05)
    args = parser.parse_args(argv)
    folder = shared_data_folder(args.folder)
    if not folder.is_dir():
        print(f"no shared data at {folder}", file=sys.stderr)
        return 1
    results = survey(folder, cutoff=args.cutoff, threshold=args.threshold, max_gap=args.max_gap,
                     min_amplitude=args.min_amplitude)
    for name, r in results.items():
        print(f"{name}: {r['trials']} trials, {r['read']} read, {r['accepted']} with an accepted "
              f"movement ({r['late']} starting after the first second); median amplitude {r['amplitude'] * 1000:.1f} mm, duration "
              f"{r['duration']:.3f} s, peak speed {r['peak_speed']:.3f} m/s, Vmax*T/L "
              f"{r['vmax_t_over_l']:.3f}, peak at {r['peak_time_fraction']:.2f} of the duration")
        for reason, count in sorted(r["reasons"].items(), key=lambda item: -item[1]):
            print(f"    {count:3d} x {reason}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
