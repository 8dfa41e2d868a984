"""Fitting the models to recorded reaching movements.

``fit`` fits one model to one movement, ``compare`` several models to one or many movements,
``fit_batch`` one model to many movements in parallel (any concurrent.futures Executor,
including Dask). See docs/tutorial-fitting.md and :mod:`reachplan.fitting.core` for the method.
"""

from .batch import compare, fit_batch, results_table, summarize
from .core import fit, fit_segment
from .models import MODELS, SpeedModel, get_model
from .result import FitFailure, FitResult

__all__ = ["fit", "fit_segment", "compare", "fit_batch", "summarize", "results_table",
           "FitResult", "FitFailure", "MODELS"]
