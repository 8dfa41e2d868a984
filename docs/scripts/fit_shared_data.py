"""Fit every trial of the two public datasets and print what docs/tutorial-fitting.md reports.

    python docs/scripts/fit_shared_data.py [FOLDER]

FOLDER (default $REACHPLAN_SHARED_DATA) holds ``tathum_aiming/`` with the TAT-HUM trial files
``par1_trial_<k>.csv`` (anywhere below it) and ``kinesis_rtg/rtgData*.txt``. Without it the
script runs on the fixtures shipped in ``tests/data`` (three TAT-HUM trials, three kinesis
trials). The whole datasets: TAT-HUM (github.com/xywang01/TAT-HUM, commit cccfd6de6d20, folder
``demo/demo_data/data_3d/trajectory_data/par1/``, 128 trials) and kinesis (github.com/ccamp83/
kinesis, commit b01db2f74eb2, ``data/rtgData.txt``, 45 trials), both MIT-licensed.

1. All five models on every trial (default preprocessing: 10 Hz cutoff, 5 % threshold).
2. Stability: beta_profile and minimum_effort refitted with cutoffs 8 / 12 Hz, thresholds
   3 / 8 %, a wider window and without filtering the model.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

import reachplan as rp

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "data"
MODELS = ["minimum_jerk", "minimum_effort", "beta_profile", "weighted", "minimum_time"]


def data_folder(argument=None) -> Path:
    """The folder of the datasets: the argument, $REACHPLAN_SHARED_DATA, else the fixtures."""
    folder = argument or os.environ.get("REACHPLAN_SHARED_DATA")
    return Path(folder) if folder else FIXTURES


def datasets(root: Path):
    tathum = []
    trials = {int(p.stem.split("_")[-1]): p for p in (root / "tathum_aiming").rglob("par1_trial_*.csv")}
    unreadable = []
    for path in (trials[k] for k in sorted(trials)):
        try:
            for recording in rp.read_recordings(path, preset="tathum"):
                tathum.append({"trial": int(path.stem.split("_")[-1]), "time": recording.time,
                               "positions": recording.positions})
        except rp.DataError as error:
            unreadable.append((path.name, str(error).split(": ")[-1]))
    kinesis = [{"trial": r.trial, "time": r.time, "positions": r.positions}
               for path in sorted((root / "kinesis_rtg").glob("rtgData*.txt"))
               for r in rp.read_recordings(path, preset="kinesis")]
    return {"tathum": tathum, "kinesis": kinesis}, unreadable


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    root = data_folder(argv[0] if argv else None)
    print(f"datasets in {root}")
    sets, unreadable = datasets(root)
    print("unreadable files:", unreadable)
    pd.set_option("display.width", 200)
    pd.set_option("display.max_columns", 30)
    tables = {}
    for name, movements in sets.items():
        start = time.perf_counter()
        table = rp.compare(movements, models=MODELS, progress=False)
        tables[name] = table
        print(f"\n=== {name}: {len(movements)} recordings, {time.perf_counter() - start:.1f} s")
        failed = table[table["status"] != "ok"].drop_duplicates("movement")
        print(f"failed movements: {len(failed)}")
        for _, row in failed.iterrows():
            print(f"  {row['movement']}: {row['reason'][:160]}")
        summary = rp.summarize(table)
        print(summary.to_string(float_format="{:.4g}".format))
        ok = table[table["status"] == "ok"]
        for model in ("minimum_effort", "beta_profile", "weighted", "minimum_time"):
            rows = ok[ok["model"] == model]
            cols = {"minimum_effort": ["order"], "beta_profile": ["a", "b", "peak_time_fraction"],
                    "weighted": ["normalized_weight"], "minimum_time": ["order"]}[model]
            print(model, rows[cols + ["duration", "r_squared"]].describe().loc[
                ["count", "mean", "25%", "50%", "75%"]].to_string(float_format="{:.3g}".format))
            bounds = rows["at_bounds"].fillna("").astype(str)
            print(f"  at a bound: {(bounds != '').sum()} ({bounds[bounds != ''].value_counts().to_dict()})")
        if "order" in ok:
            mt = ok[ok["model"] == "minimum_time"]["order"].value_counts().sort_index()
            print("minimum_time orders:", mt.to_dict())
        seg = ok[ok["model"] == "minimum_jerk"]
        print("data between onset and offset (5 % threshold): median duration "
              f"{seg['segment_duration'].median():.3f} s, distance "
              f"{seg['segment_distance'].median():.4f} m, peak speed "
              f"{seg['segment_peak_speed'].median():.3f} m/s, Vmax*T/L "
              f"{seg['segment_vmax_t_over_l'].median():.3f}, peak at "
              f"{seg['segment_peak_time_fraction'].median():.3f} of the segment")
        beta = ok[ok["model"] == "beta_profile"]
        print(f"beta_profile: peak speed {beta['peak_speed'].median():.3f} m/s, amplitude "
              f"{beta['amplitude'].median():.4f} m, Vmax*T/L {beta['vmax_t_over_l'].median():.3f}")

    print("\n=== stability (beta_profile, minimum_effort)")
    variants = {"cutoff 8 Hz": dict(cutoff=8.0), "cutoff 12 Hz": dict(cutoff=12.0),
                "threshold 3 %": dict(threshold=0.03), "threshold 8 %": dict(threshold=0.08),
                "margin 1.0": dict(margin=1.0), "no model filtering": dict(filter_model=False)}
    for name, movements in sets.items():
        base = tables[name]
        base = base[(base["status"] == "ok") & base["model"].isin(["beta_profile", "minimum_effort"])]
        base = base.set_index(["movement", "model"])
        for label, options in variants.items():
            table = rp.compare(movements, models=["beta_profile", "minimum_effort"], progress=False,
                               **options)
            table = table[table["status"] == "ok"].set_index(["movement", "model"])
            common = base.index.intersection(table.index)
            out = []
            for column in ("duration", "a", "b", "order"):
                pairs = [(base.loc[i, column], table.loc[i, column]) for i in common
                         if np.isfinite(base.loc[i, column]) and np.isfinite(table.loc[i, column])]
                if pairs:
                    pairs = np.array(pairs)
                    change = np.median(np.abs(pairs[:, 1] - pairs[:, 0]) / np.abs(pairs[:, 0]))
                    medians = np.median(pairs, axis=0)
                    out.append(f"{column} {medians[0]:.3g}->{medians[1]:.3g} "
                               f"(median |change| {100 * change:.1f} %)")
            winners = table.reset_index()
            best = winners[winners["best_bic"]]["model"].value_counts().to_dict()
            print(f"{name:8s} {label:18s} " + "; ".join(out) + f"; BIC winners {best}")


if __name__ == "__main__":
    sys.exit(main())
