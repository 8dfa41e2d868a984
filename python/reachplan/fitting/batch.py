"""Many movements, several models: ``fit_batch``, ``compare`` and ``summarize``.

Work is split into chunks of movements and sent to a :class:`concurrent.futures.Executor`:
by default a :class:`~concurrent.futures.ProcessPoolExecutor` over all local cores; any other
executor works the same way, e.g. a Dask cluster's ``distributed.Client(...).get_executor()``.
A movement that cannot be fitted gives a :class:`FitFailure` with the reason; the batch goes on.
"""

from __future__ import annotations

import math
import os
from typing import Any, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ..exceptions import InvalidArgumentError, ReachplanError
from .result import FitFailure, FitResult

__all__ = ["fit_batch", "compare", "summarize", "results_table"]

DEFAULT_MODELS = ("minimum_jerk", "minimum_effort", "beta")


def _movement_arrays(movement, index):
    """(identifier, time, positions) of one movement: a Recording-like object (``time``,
    ``positions``, optional ``trial``), a mapping with ``time``/``positions`` or a pair."""
    if hasattr(movement, "time") and hasattr(movement, "positions"):
        trial = getattr(movement, "trial", None)
        return (index if trial is None else trial), movement.time, movement.positions
    if isinstance(movement, dict) and "time" in movement and "positions" in movement:
        return movement.get("trial", index), movement["time"], movement["positions"]
    if isinstance(movement, (tuple, list)) and len(movement) == 2:
        return index, movement[0], movement[1]
    raise InvalidArgumentError(
        f"movements[{index}] must be a Recording, a mapping with 'time' and 'positions' or a "
        f"pair (t, positions), got {type(movement).__name__}", "movements")


def _fit_one(identifier, time, positions, model, options):
    from .core import fit

    try:
        return fit(time, positions, model=model, movement=identifier, **options)
    except ReachplanError as error:
        return FitFailure(identifier, model, str(error), type(error).__name__)
    except Exception as error:  # a bug: reported per movement, the batch goes on
        return FitFailure(identifier, model, f"internal error: {error!r}", "InternalError")


def _fit_chunk(tasks, options):
    """Worker entry point (module level, picklable): fit every (id, t, x, model) task."""
    return [_fit_one(identifier, time, positions, model, options)
            for identifier, time, positions, model in tasks]


def _run(tasks, options, executor, workers, progress, chunk_size):
    from tqdm.auto import tqdm

    total = len(tasks)
    if workers is not None:
        workers = int(workers)
        if workers < 1:
            raise InvalidArgumentError(f"workers must be an integer >= 1, got {workers}",
                                       "workers")
    show = bool(progress) and total > 1
    bar = tqdm(total=total, disable=not show, desc="fitting", unit="fit")
    results: List[Any] = [None] * total
    own = None
    try:
        if executor is None:
            workers = workers or os.cpu_count() or 1
            if workers == 1 or total < 8:
                for i, task in enumerate(tasks):
                    results[i] = _fit_chunk([task], options)[0]
                    bar.update(1)
                return results
            from concurrent.futures import ProcessPoolExecutor

            own = executor = ProcessPoolExecutor(max_workers=workers)
        if chunk_size is None:
            slots = workers or 4
            chunk_size = max(1, min(50, math.ceil(total / (4 * slots))))
        from concurrent.futures import as_completed

        futures = {}
        for start in range(0, total, chunk_size):
            chunk = tasks[start:start + chunk_size]
            futures[executor.submit(_fit_chunk, chunk, options)] = (start, len(chunk))
        for future in as_completed(futures):
            start, count = futures[future]
            try:
                chunk_results = future.result()
            except Exception as error:  # a worker died or could not unpickle
                chunk_results = [FitFailure(tasks[start + j][0], tasks[start + j][3],
                                            f"worker failed: {error!r}", "InternalError")
                                 for j in range(count)]
            results[start:start + count] = chunk_results
            bar.update(count)
        return results
    finally:
        bar.close()
        if own is not None:
            own.shutdown()


def fit_batch(movements: Iterable, *, model: str = "minimum_jerk", executor=None,
              workers: Optional[int] = None, progress: bool = True,
              chunk_size: Optional[int] = None, **options) -> List[Any]:
    """Fit one model to many movements, in parallel.

    Parameters
    ----------
    movements : iterable
        Recordings (objects with ``time``, ``positions`` and optionally ``trial``, as
        :func:`reachplan.read_recordings` returns), mappings ``{"time", "positions"}`` or
        pairs ``(t, positions)``.
    model : str
        As in :func:`reachplan.fit`.
    executor : concurrent.futures.Executor, optional
        Where to run: default a ProcessPoolExecutor over ``workers`` local processes. Pass e.g.
        ``distributed.Client(...).get_executor()`` to run on a Dask cluster.
    workers : int, optional
        Local processes (default: all cores; 1 runs in this process).
    progress : bool
        Show a tqdm progress bar.
    chunk_size : int, optional
        Movements per task sent to the executor.
    **options
        Options of :func:`reachplan.fit` (fixed, bounds, cutoff, threshold, ...).

    Returns
    -------
    list of FitResult or FitFailure
        In the order of ``movements``; a FitFailure (``ok`` False) carries the reason.
    """
    items = [_movement_arrays(m, i) for i, m in enumerate(movements)]
    tasks = [(identifier, time, positions, model) for identifier, time, positions in items]
    return _run(tasks, options, executor, workers, progress, chunk_size)


def _row(result) -> dict:
    if not result.ok:
        return {"movement": result.movement, "model": result.model, "status": "failed",
                "reason": result.reason}
    row = {"movement": result.movement, "model": result.model, "status": "ok",
           "reason": "; ".join(result.warnings)}
    for name, value in result.params.items():
        error = result.stderr.get(name)
        if np.ndim(value) == 0:
            row[name] = value
            row[f"{name}_stderr"] = error
        else:
            axes = ("x", "y", "z") if len(value) <= 3 else [str(i) for i in range(len(value))]
            for i, v in enumerate(value):
                row[f"{name}_{axes[i]}"] = float(v)
                row[f"{name}_{axes[i]}_stderr"] = float(error[i])
    row.update(rmse_position=result.rmse_position, rmse_speed=result.rmse_speed,
               r_squared=result.r_squared, aic=result.aic, bic=result.bic,
               n_samples=result.n_samples, n_parameters=result.n_parameters,
               converged=result.converged, at_bounds=",".join(result.at_bounds),
               peak_speed=result.peak_speed, peak_time_fraction=result.peak_time_fraction,
               vmax_t_over_l=result.vmax_t_over_l,
               segment_onset=result.segment.onset if result.segment is not None else np.nan,
               segment_offset=result.segment.offset if result.segment is not None else np.nan)
    for name, value in result.segment_summary.items():
        row[f"segment_{name}"] = value
    return row


def results_table(results: Sequence) -> "pandas.DataFrame":
    """One row per FitResult / FitFailure: parameters, standard errors (``<name>_stderr``),
    RMSE, R^2, AIC, BIC, flags and kinematic summaries; ``status`` is "ok" or "failed" with
    the ``reason``."""
    import pandas as pd

    return pd.DataFrame([_row(r) for r in results])


def compare(t, positions=None, *, models: Sequence[str] = DEFAULT_MODELS, executor=None,
            workers: Optional[int] = None, progress: bool = True, **options):
    """Fit several models to the same movement(s) and rank them by AIC and BIC.

    Call it as ``compare(t, positions, models=...)`` for one movement or
    ``compare(movements, models=...)`` for many (see :func:`fit_batch`).

    Returns
    -------
    pandas.DataFrame
        One row per (movement, model) (columns of :func:`results_table`) plus ``delta_aic``,
        ``delta_bic`` (difference to the movement's best model) and the booleans
        ``best_aic`` and ``best_bic``. :func:`summarize` condenses it over movements.
    """
    return _compare(t, positions, models=models, executor=executor, workers=workers,
                    progress=progress, **options)[0]


def _compare(t, positions=None, *, models=DEFAULT_MODELS, executor=None, workers=None,
             progress=True, **options):
    """compare() returning (table, results) (the results in table order)."""
    if isinstance(models, str):
        models = [models]
    models = list(models)
    if not models:
        raise InvalidArgumentError("models must name at least one model, got []", "models")
    from .models import get_model

    for m in models:
        get_model(m)
    if positions is not None:
        movements = [(t, positions)]
        if workers is None and executor is None:
            workers = 1
    else:
        movements = list(t)
    items = [_movement_arrays(m, i) for i, m in enumerate(movements)]
    tasks = [(identifier, time, pos, model) for identifier, time, pos in items
             for model in models]
    results = _run(tasks, options, executor, workers, progress, None)
    table = results_table(results)
    for column in ("aic", "bic"):
        if column not in table:
            table[column] = np.nan
    ok = table["status"] == "ok"
    for criterion in ("aic", "bic"):
        best = table[ok].groupby("movement", sort=False)[criterion].transform("min")
        table[f"delta_{criterion}"] = np.nan
        table.loc[ok, f"delta_{criterion}"] = table.loc[ok, criterion] - best
        table[f"best_{criterion}"] = False
        table.loc[ok, f"best_{criterion}"] = table.loc[ok, f"delta_{criterion}"] == 0.0
    return table, results


def summarize(table) -> "pandas.DataFrame":
    """Summary over movements of a :func:`compare` table, one row per model: fits that
    succeeded and failed, how often the model is best by AIC and by BIC, the median
    delta AIC / BIC, median RMSE of speed and position, median R^2 and the median of each
    shape parameter."""
    import pandas as pd

    rows = []
    for model, group in table.groupby("model", sort=False):
        ok = group[group["status"] == "ok"]
        row = {"model": model, "fitted": len(ok), "failed": int((group["status"] != "ok").sum()),
               "best_aic": int(ok.get("best_aic", pd.Series(dtype=bool)).sum()),
               "best_bic": int(ok.get("best_bic", pd.Series(dtype=bool)).sum())}
        for column in ("delta_aic", "delta_bic", "rmse_speed", "rmse_position", "r_squared",
                       "duration", "peak_time_fraction", "vmax_t_over_l", "order", "a", "b",
                       "normalized_weight"):
            if column in ok and ok[column].notna().any():
                row[f"median_{column}"] = float(ok[column].median())
        rows.append(row)
    return pd.DataFrame(rows).set_index("model")
