"""Fitting one model to one movement: ``fit`` (raw recording) and ``fit_segment``.

Method (the decisions the issue left open; docs/tutorial-fitting.md, section 7):

1. The recording is preprocessed (:func:`reachplan.preprocess`: resampling, zero-phase
   Butterworth low-pass, differentiation) and segmented (:func:`reachplan.segment_movements`).
2. Timing and shape come from a nonlinear least-squares fit of the **speed profile**
   ``v(t) = (L/T) p'(s)`` to the observed speed over a window around the segment (the
   segment widened by ``margin`` times its duration on each side, clipped half-way to
   neighbouring segments): parameters ``start_time``, ``end_time`` (hence ``duration``),
   ``amplitude`` L and the shape, with ``start_time < peak < end_time`` inside the window.
   The model is passed through the same preprocessing as the data (central difference and
   zero-phase filter, ``filter_model=True``), which removes the filter's bias. scipy's
   MINPACK Levenberg-Marquardt with the analytic Jacobian runs first; if its optimum leaves
   the bounds, ``least_squares`` (trust-region reflective) with the bounds takes over.
3. The positions ``start`` and ``end`` then follow from the **positions** by linear least
   squares, ``x(t) = start + (end - start) p(s)`` per axis (exact, no iteration).
4. Standard errors from the Jacobian J at the solution. Residuals of filtered, differentiated
   data are correlated, so the textbook ``s^2 (J^T J)^-1`` is too small; the default
   (``covariance="noise"``) is the sandwich ``s^2 (J^T J)^-1 J^T R J (J^T J)^-1`` with R the
   exact correlation of white position noise after the preprocessing. ``"hac"`` (Newey-West,
   Bartlett weights over ``rate/cutoff`` lags, robust to misfit) and ``"classic"`` are options.
   A singular J gives NaN and a diagnostic.
5. AIC = n ln(RSS/n) + 2k and BIC = n ln(RSS/n) + k ln n over the n speed samples of the
   window, with k the number of free speed-model parameters (timing, amplitude, shape; for
   ``minimum_time`` the chosen order counts as one). ``start``/``end`` and the noise
   variance are the same for every model and are not counted.
"""

from __future__ import annotations

import functools
import math
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from .. import _core, _validation
from ..exceptions import DataError, InvalidArgumentError, ReachplanError
from .models import SpeedModel, core_kernel_shape, get_model, parameter_names
from .result import FitResult, _TrajectorySpec

__all__ = ["fit", "fit_segment"]

_POSITION_NAMES = ("start", "end")


# ------------------------------------------------------------------------------ raw input
def _as_recording_arrays(t, positions) -> Tuple[np.ndarray, np.ndarray, bool]:
    try:
        time = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise DataError(f"t must be an array of times in s, got {_short(t)}", "t") from None
    try:
        pos = np.asarray(positions, dtype=float)
    except (TypeError, ValueError):
        raise DataError(f"positions must be an array of shape (N,) or (N, dims), got "
                        f"{_short(positions)}", "positions") from None
    if time.ndim != 1:
        raise DataError(f"t must be 1-D (N,), got shape {time.shape}", "t")
    scalar = pos.ndim == 1
    if scalar:
        pos = pos[:, None]
    if pos.ndim != 2 or pos.shape[0] != time.size:
        raise DataError(f"positions must have shape (N,) or (N, dims) with N = len(t) = "
                        f"{time.size}, got {np.shape(positions)}", "positions")
    return time, pos, scalar


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _segment_distance(kinematics, segment) -> float:
    i, j = segment.onset_index, segment.offset_index
    return float(np.nansum(kinematics.speed[i:j + 1]) / kinematics.rate)


def _select_segment(kinematics, segments, segment):
    from ..segmentation import Segment

    if isinstance(segment, Segment):
        return segment
    if isinstance(segment, str):
        if segment != "largest":
            raise InvalidArgumentError(
                f"segment must be 'largest', an index or a Segment, got {segment!r}", "segment")
        accepted = [s for s in segments if s.accepted]
        if not accepted:
            reasons = "; ".join(f"{s.onset:.3g}-{s.offset:.3g} s: {s.reason}" for s in segments)
            raise DataError("no accepted movement segment in the recording"
                            + (f" (rejected: {reasons})" if reasons else
                               " (the speed never rose above the threshold)"), "positions")
        return max(accepted, key=lambda s: _segment_distance(kinematics, s))
    index = _validation.integer("segment", segment)
    if not -len(segments) <= index < len(segments):
        raise InvalidArgumentError(
            f"segment index must be in range for the {len(segments)} segments found, got "
            f"{index}", "segment")
    chosen = segments[index]
    if not chosen.accepted:
        raise DataError(f"segment {index} was rejected: {chosen.reason}", "segment")
    return chosen


def fit(t, positions, *, model: str = "minimum_jerk", segment="largest",
        fixed: Optional[Mapping[str, Any]] = None, bounds: Optional[Mapping[str, Any]] = None,
        initial: Optional[Mapping[str, Any]] = None, margin: float = 0.5,
        covariance: str = "noise", filter_model: bool = True, rate=None, cutoff=10.0, filter_order=2, max_gap=0.05,
        differentiation="central", threshold=0.05, min_duration=0.1, dwell=0.0,
        min_peak_speed=None, movement=None, preprocessing: Optional[Mapping] = None,
        segmentation: Optional[Mapping] = None) -> FitResult:
    """Fit a model to one recorded movement.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s, strictly increasing (irregular spacing is resampled).
    positions : array_like, shape (N,) or (N, dims)
        Positions as recorded (rest before and after the movement), NaN where missing.
    model : str
        ``"minimum_jerk"``, ``"minimum_effort"`` (real ``order``), ``"beta"`` (``a``, ``b``),
        ``"weighted"`` (``normalized_weight``) or ``"minimum_time"`` (integer ``order``).
    segment : "largest", int or Segment
        Which movement of the recording: the accepted segment covering the largest
        distance (default), an index into the segments found, or a Segment.
    fixed : mapping, optional
        Parameters held fixed, e.g. ``{"order": 3.5}`` or ``{"start": [0, 0, 0]}``.
    bounds : mapping, optional
        ``{name: (low, high)}`` overriding the default bounds.
    initial : mapping, optional
        Starting values overriding the automatic ones.
    margin : float
        Fit window: the segment widened by ``margin`` times its duration on each side.
    covariance : {"noise", "hac", "classic"}
        Standard errors: the sandwich with the exact correlation of white position noise after
        the preprocessing (default), the Newey-West sandwich (robust to model misfit) or the
        textbook ``s^2 (J^T J)^-1`` (too small for filtered data).
    filter_model : bool
        Pass the model's speed through the same low-pass filter as the data before comparing
        (default True; removes the filter's bias on duration and shape).
    rate, cutoff, filter_order, max_gap, differentiation
        Preprocessing options of :func:`reachplan.preprocess`.
    threshold, min_duration, dwell, min_peak_speed
        Segmentation options of :func:`reachplan.segment_movements`.
    movement : object, optional
        An identifier stored in the result (``result.movement``).
    preprocessing, segmentation : mapping, optional
        Further options of :func:`reachplan.preprocess` (``interpolation``, ``max_speed``,
        ``jump_ratio``, ...) and :func:`reachplan.segment_movements` (``noise_ratio``).

    Returns
    -------
    FitResult

    Raises
    ------
    DataError
        The recording cannot be used (no movement, all missing, too few samples, ...).
    """
    from ..preprocessing import preprocess
    from ..segmentation import segment_movements

    adapter = get_model(model)
    time, pos, scalar = _as_recording_arrays(t, positions)
    kinematics = preprocess(time, pos, rate=rate, cutoff=cutoff, filter_order=filter_order,
                            max_gap=max_gap, differentiation=differentiation,
                            **dict(preprocessing or {}))
    segments = segment_movements(kinematics.time, kinematics.speed, threshold=threshold,
                                 min_duration=min_duration, dwell=dwell,
                                 min_peak_speed=min_peak_speed, **dict(segmentation or {}))
    chosen = _select_segment(kinematics, segments, segment)
    return fit_segment(kinematics, chosen, model=adapter, fixed=fixed, bounds=bounds,
                       initial=initial, margin=margin, covariance=covariance,
                       filter_model=filter_model, filter_order=filter_order, scalar=scalar,
                       movement=movement, neighbours=segments)


# ------------------------------------------------------------------------------ one segment
def _window(kinematics, segment, margin, neighbours):
    """Contiguous window of the uniform kinematics grid around the segment: (grid times,
    mask of usable samples, speed, positions, whether every sample is usable) of the
    window."""
    time = np.asarray(kinematics.time, dtype=float)
    onset, offset = float(segment.onset), float(segment.offset)
    span = offset - onset
    lo, hi = onset - margin * span, offset + margin * span
    for other in neighbours or ():
        if other.offset < onset:
            lo = max(lo, 0.5 * (other.offset + onset))
        elif other.onset > offset:
            hi = min(hi, 0.5 * (other.onset + offset))
    i0, i1 = int(time.searchsorted(lo, side="left")), int(time.searchsorted(hi, side="left"))
    i1 = min(max(i1, i0 + 1), time.size)
    speed = np.asarray(kinematics.speed, dtype=float)[i0:i1]
    positions = np.asarray(kinematics.positions, dtype=float)
    if positions.ndim == 1:
        positions = positions[:, None]
    positions = positions[i0:i1]
    if math.isfinite(float(speed.sum()) + float(positions.sum())):
        # no NaN or infinity anywhere (either would make a sum non-finite)
        return time[i0:i1], np.ones(speed.size, dtype=bool), speed, positions, True
    usable = np.isfinite(speed) & np.all(np.isfinite(positions), axis=1)
    return time[i0:i1], usable, speed, positions, bool(usable.all())


@functools.lru_cache(maxsize=32)
def _butter(rate: float, cutoff: float, order: int) -> np.ndarray:
    from scipy.signal import butter

    sos = butter(int(order), float(cutoff), fs=float(rate), output="sos")
    return sos


@functools.lru_cache(maxsize=32)
def _filter_response(rate: float, cutoff, order: int) -> np.ndarray:
    """Impulse response (odd length, symmetric) of the zero-phase Butterworth low-pass
    (sosfiltfilt of butter(order, cutoff)) at ``rate``, truncated below 1e-10 of its peak."""
    from scipy.signal import butter, sosfiltfilt

    if not cutoff:
        return np.ones(1)
    half = int(20 * rate / cutoff) + 20
    impulse = np.zeros(2 * half + 1)
    impulse[half] = 1.0
    response = sosfiltfilt(_butter(rate, cutoff, order), impulse, padlen=0)
    keep = np.nonzero(np.abs(response) > 1e-10 * np.abs(response).max())[0]
    width = int(max(half - keep[0], keep[-1] - half))
    response = response[half - width:half + width + 1]
    return 0.5 * (response + response[::-1])


class _ModelFilter:
    """The preprocessing applied to the model's velocity along the path: the zero-phase
    Butterworth low-pass and the central difference (both linear, so they apply to the
    Jacobian columns too). The fitted model is compared with the data as the data were
    processed, which removes their bias: a 10 Hz filter turns a Beta(2, 4) profile of 0.5 s
    into a Beta(2.3, 4.9)-like one, and central differences at 100 Hz bias b by 5 %.

    Inside a recording the zero-phase filter is a convolution with its (symmetric) impulse
    response; the model is at rest outside the movement, so zero padding is exact at the
    window's ends. A central difference of positions is the mean velocity over
    [t - h, t + h]; Simpson's rule gives it from the model velocity as (v[i-1] + 4 v[i] +
    v[i+1]) / 6 with an O(h^4) error. Both are folded into one kernel."""

    def __init__(self, rate, cutoff, order, central):
        self.rate, self.cutoff, self.order, self.central = float(rate), cutoff, int(order), central
        self.sos, self.pad = None, 0
        if cutoff:
            self.sos = np.ascontiguousarray(_butter(self.rate, float(cutoff), self.order))
            # zeros appended so that the forward pass's tail has decayed (< 1e-10) before the
            # backward pass starts: the IIR forward-backward pass then equals the convolution
            self.pad = _filter_response(self.rate, cutoff, self.order).size // 2 + 1

    def noise_adjoint(self, matrix, positions_only=False):
        """M^T applied to the columns of ``matrix`` (zero-padded, so that nothing spills),
        with M the map from white position noise to the processed speeds (filter after the
        central difference) or positions (filter only). Then J^T M M^T J = G^T G."""
        return _core.noise_adjoint(np.ascontiguousarray(matrix, dtype=np.float64), self.sos,
                                   self.pad, bool(self.central and not positions_only))

    def noise_scale(self, positions_only=False):
        """(M M^T)_ii, the variance of processed white noise of unit variance."""
        return _noise_scale(self.rate, self.cutoff, self.order,
                            self.central and not positions_only)


@functools.lru_cache(maxsize=32)
def _model_filter(rate: float, cutoff, order: int, central: bool) -> _ModelFilter:
    return _ModelFilter(rate, cutoff, order, central)


def _bounds_for(adapter: SpeedModel, names, segment, time, rate, user_bounds, use_end):
    span = float(segment.offset - segment.onset)
    dt = 1.0 / rate
    peak = float(segment.peak_time)
    default = {
        "start_time": (float(time[0]) - (0.0 if use_end else span), peak - dt),
        "end_time": (peak + dt, float(time[-1]) + dt),
        "duration": (max(3.0 * dt, 0.2 * span), 5.0 * span + 10.0 * dt),
        "amplitude": (0.0, math.inf),
    }
    default.update(adapter.shape_bounds)
    for name, value in (user_bounds or {}).items():
        if name not in default:
            continue
        try:
            lo, hi = (float(v) for v in value)
        except (TypeError, ValueError):
            raise InvalidArgumentError(
                f"bounds[{name!r}] must be a pair (low, high), got {value!r}", "bounds") from None
        if not lo < hi:
            raise InvalidArgumentError(
                f"bounds[{name!r}] must have low < high, got {value!r}", "bounds")
        default[name] = (lo, hi)
    return {name: default[name] for name in names}


def _check_names(kind, mapping, allowed):
    if mapping is None:
        return {}
    if not isinstance(mapping, Mapping):
        raise InvalidArgumentError(f"{kind} must be a mapping of parameter names, got "
                                   f"{_short(mapping)}", kind)
    unknown = [k for k in mapping if k not in allowed]
    if unknown:
        raise InvalidArgumentError(
            f"{kind} has unknown parameter {unknown[0]!r}; this model has "
            f"{', '.join(allowed)}", kind)
    return dict(mapping)


@functools.lru_cache(maxsize=64)
def _noise_scale(rate: float, cutoff, order: int, central: bool) -> float:
    response = _filter_response(rate, cutoff, order)
    if central:
        response = np.convolve(response, np.array([0.5, 0.0, -0.5]))
    return float(response @ response)


@functools.lru_cache(maxsize=64)
def _noise_correlation(rate: float, cutoff, order: int, central: bool) -> np.ndarray:
    """Autocorrelation (lags 0, 1, ...) of white position noise after the preprocessing: the
    low-pass filter, for speeds (``central``) after the central difference
    (x[i+1] - x[i-1]) / 2h."""
    response = _filter_response(rate, cutoff, order)
    if central:
        response = np.convolve(response, np.array([0.5, 0.0, -0.5]))
    full = np.correlate(response, response, mode="full")[response.size - 1:]
    full = full / full[0]
    cut = np.nonzero(np.abs(full) > 1e-5)[0]
    return full[:cut[-1] + 1] if cut.size else full[:1]


def _noise_model(operator, positions_only=False):
    """What _hac_covariance needs for covariance="noise": (adjoint, scale) of the
    preprocessing operator, or the trivial correlation [1] without preprocessing."""
    if operator is None:
        return np.ones(1)
    return (lambda matrix: operator.noise_adjoint(matrix, positions_only),
            operator.noise_scale(positions_only))


def _correlation(operator, positions_only=False) -> np.ndarray:
    if operator is None:
        return np.ones(1)
    return _noise_correlation(operator.rate, operator.cutoff, operator.order,
                              operator.central and not positions_only)


def _hac_covariance(jacobian, residuals, lags, method, warnings_list, names, correlation=None):
    n, k = jacobian.shape
    if k == 0:
        return np.zeros((0, 0))
    normal = jacobian.T @ jacobian
    # singular values of J are the square roots of the eigenvalues of J^T J; scale the columns
    # first so that the test is about identifiability, not units
    norms = np.sqrt(normal.diagonal())
    with np.errstate(all="ignore"):
        scaled = normal / (norms[:, None] * norms[None, :])
        eigen = np.linalg.eigvalsh(scaled) if np.isfinite(scaled).all() else np.full(k, np.nan)
    if not np.isfinite(eigen).all() or not (norms > 0).all() or eigen[0] <= 1e-13 * eigen[-1]:
        warnings_list.append(
            "the Jacobian is singular at the solution: no error bars (some of "
            f"{', '.join(names)} are not determined by the data; fix one or narrow the window)")
        return np.full((k, k), np.nan)
    try:
        inverse = np.linalg.inv(normal)
    except np.linalg.LinAlgError:
        warnings_list.append("the Jacobian is singular at the solution: no error bars")
        return np.full((k, k), np.nan)
    dof = max(n - k, 1)
    if method == "classic":
        return inverse * float(residuals @ residuals) / dof
    # sum over lags l of w_l (G[l:]^T G[:-l] + transpose) = G^T W G, W Toeplitz with w_|l|
    if method == "noise":
        if isinstance(correlation, tuple):  # (adjoint, scale): J^T R J = (M^T J)^T (M^T J) / scale
            adjoint, scale = correlation
            g = adjoint(jacobian)
            meat = (g.T @ g) / scale
        else:
            rho = correlation if correlation is not None else np.ones(1)
            meat = _toeplitz_quadratic(jacobian, rho)
        variance = float(residuals @ residuals) / dof
        return inverse @ meat @ inverse * variance
    g = jacobian * residuals[:, None]
    bartlett = 1.0 - np.arange(lags + 1) / (lags + 1.0)
    meat = _toeplitz_quadratic(g, bartlett)
    return inverse @ meat @ inverse * (n / dof)


def _toeplitz_quadratic(matrix, weights):
    """``matrix.T @ W @ matrix`` for the symmetric Toeplitz W with first row ``weights``
    (zero beyond), by FFT: the circular correlation equals the linear one once the length
    covers n + len(weights)."""
    n = matrix.shape[0]
    if weights.size == 1:
        return weights[0] * (matrix.T @ matrix)
    size = 1 << int(math.ceil(math.log2(n + weights.size)))
    spectrum = _toeplitz_spectrum(size, weights.tobytes())
    transform = np.fft.rfft(np.ascontiguousarray(matrix.T), n=size)
    return ((transform.conj() * spectrum) @ transform.T).real / size


@functools.lru_cache(maxsize=64)
def _toeplitz_spectrum(size, weights_bytes):
    weights = np.frombuffer(weights_bytes)
    kernel = np.zeros(size)
    kernel[:weights.size] = weights
    kernel[size - weights.size + 1:] = weights[:0:-1]
    spectrum = np.fft.rfft(kernel).real
    multiplicity = np.full(spectrum.size, 2.0)
    multiplicity[0] = 1.0
    if size % 2 == 0:
        multiplicity[-1] = 1.0
    return spectrum * multiplicity


def _levenberg_marquardt(residual, jacobian, x0, ftol, xtol, maxfev):
    """MINPACK's lmder (analytic Jacobian, no bounds): (x, ier, message), as
    ``scipy.optimize.leastsq(residual, x0, Dfun=jacobian, full_output=True, ftol=ftol,
    xtol=xtol, maxfev=maxfev)`` returns them. The fit only needs these three, so the MINPACK
    engine that leastsq wraps is called directly when scipy has it (skipping leastsq's input
    checks, which re-evaluate the model, and its full_output covariance); otherwise, or for
    a message other than the convergence ones, through leastsq itself."""
    lmder = _scipy_optimize()[2]
    if lmder is not None:
        try:
            # a copy: MINPACK works on x in place (leastsq flattens a copy too)
            x, ier = lmder(residual, jacobian, np.array(x0, dtype=float), (), 0, 0, ftol,
                           xtol, 0.0, maxfev, 100, None)
        except TypeError:  # another signature in this scipy version
            pass
        else:
            if ier in (1, 2, 3):
                return x, ier, _LM_MESSAGES[ier].format(ftol=ftol, xtol=xtol)
    from scipy.optimize import leastsq

    x, _, _, text, ier = leastsq(residual, x0, Dfun=jacobian, full_output=True, ftol=ftol,
                                 xtol=xtol, maxfev=maxfev)
    return x, ier, text


@functools.lru_cache(maxsize=None)
def _scipy_optimize():
    """(OptimizeResult, least_squares, lmder or None), imported on first use (importing
    scipy.optimize takes a while; ``import reachplan`` does not need it)."""
    from scipy.optimize import OptimizeResult, least_squares

    try:  # the engine of scipy.optimize.leastsq and least_squares(method="lm")
        from scipy.optimize._minpack import _lmder
    except ImportError:  # pragma: no cover - other scipy layouts go through leastsq
        _lmder = None
    return OptimizeResult, least_squares, _lmder

# scipy.optimize.leastsq's messages for the convergence codes (gtol = 0 excludes 4)
_LM_MESSAGES = {
    1: "Both actual and predicted relative reductions in the sum of squares\n  are at most "
       "{ftol:f}",
    2: "The relative error between two consecutive iterates is at most {xtol:f}",
    3: "Both actual and predicted relative reductions in the sum of squares\n  are at most "
       "{ftol:f} and the relative error between two consecutive iterates is at \n  most "
       "{xtol:f}",
}


@functools.lru_cache(maxsize=64)
def _jacobian_transform(jac_names, jac_inames, free, use_end):
    """(model Jacobian columns) @ transform = Jacobian of the free internal parameters."""
    transform = np.eye(len(jac_names))
    if use_end:
        i0, i1 = jac_names.index("start_time"), jac_names.index("duration")
        transform[i1, i0] = -1.0  # d/d start_time at fixed end_time = d/dt0 - d/dT
    transform = transform[:, [jac_inames.index(n) for n in free]]
    transform.setflags(write=False)
    return transform


def _python_problem(speed_function, values, free, use_end, adapter, grid, peak_speed_data,
                    jac_names, all_usable, usable, speed, transform):
    """Callbacks (residual, free Jacobian, (speed, free Jacobian), set_soft) of the fit of a
    model evaluated in Python, caching the last evaluation."""
    cache = {}

    def evaluate(x):
        key = x.tobytes()
        if cache.get("key") != key:
            for name, v in zip(free, x.tolist()):
                values[name] = v
            if use_end:
                values["duration"] = values["end_time"] - values["start_time"]
            shape = {n: values[n] for n in adapter.shape_names}
            try:
                model_speed, jac = speed_function(values["start_time"], values["duration"],
                                                  values["amplitude"], shape)
            except ReachplanError:
                if not cache.get("soft"):
                    raise
                # outside the model's domain (a < 1, duration < 0, ...) during the
                # unbounded first attempt: a large residual makes the step shrink
                model_speed = np.full(grid.size, 1e3 * peak_speed_data)
                jac = np.zeros((grid.size, len(jac_names)))
            if not all_usable:
                model_speed, jac = model_speed[usable], jac[usable]
            cache["key"], cache["value"], cache["jac"] = key, model_speed, jac
            cache["residual"] = cache["free_jac"] = None
        return cache["value"], cache["jac"]

    def residual(x):
        evaluate(x)
        if cache["residual"] is None:
            cache["residual"] = cache["value"] - speed
        return cache["residual"]

    def free_jacobian(x):
        evaluate(x)
        if cache["free_jac"] is None:
            cache["free_jac"] = cache["jac"] @ transform
        return cache["free_jac"]

    def evaluate_free(x):
        return evaluate(x)[0], free_jacobian(x)

    def set_soft(flag):
        cache["soft"] = flag

    return residual, free_jacobian, evaluate_free, set_soft


def fit_segment(kinematics, segment, *, model="minimum_jerk", fixed=None, bounds=None,
                initial=None, margin=0.5, covariance="noise", filter_model=True,
                filter_order=None, scalar=None, movement=None, neighbours=None,
                force_bounded=False) -> FitResult:
    """Fit a model to one segment of preprocessed kinematics.

    ``kinematics`` is a :class:`reachplan.Kinematics` (``time``, ``positions``, ``speed``,
    ``rate``, ``cutoff``), ``segment`` a :class:`reachplan.Segment` of it; the other options
    are those of :func:`fit` (``scalar``: return float positions, default: 1-D data;
    ``filter_order``: of the preprocessing filter, default ``kinematics.filter_order`` or 2).
    """
    OptimizeResult, least_squares, _ = _scipy_optimize()
    adapter = get_model(model)
    if covariance not in ("noise", "hac", "classic"):
        raise InvalidArgumentError(
            f"covariance must be 'noise', 'hac' or 'classic', got {covariance!r}", "covariance")
    margin = _validation.real("margin", margin)
    if not (math.isfinite(margin) and margin >= 0):
        raise InvalidArgumentError(f"margin must be a finite number >= 0, got {margin!r}",
                                   "margin")
    names = parameter_names(adapter)
    allowed = names + _POSITION_NAMES
    fixed = _check_names("fixed", fixed, allowed)
    initial = _check_names("initial", initial, allowed)
    _check_names("bounds", bounds, allowed + ("end_time",))
    rate = float(kinematics.rate)
    grid, usable, speed, positions, all_usable = _window(kinematics, segment, margin,
                                                         neighbours)
    cutoff = getattr(kinematics, "cutoff", None)
    central = getattr(kinematics, "differentiation", "central") == "central"
    if filter_order is None:
        filter_order = getattr(kinematics, "filter_order", 2)
    operator = _model_filter(rate, cutoff, int(filter_order), central) \
        if (cutoff or central) else None
    filter_ = operator if filter_model else None
    if not all_usable:
        time, speed, positions = grid[usable], speed[usable], positions[usable]
    else:
        time = grid
    dims = positions.shape[1] if positions.ndim == 2 else 1
    if scalar is None:
        scalar = dims == 1
    if time.size < len(names) + 3:
        raise DataError(f"the fit window of the segment {segment.onset:.4g}-{segment.offset:.4g} s "
                        f"holds {time.size} usable samples, fewer than the "
                        f"{len(names) + 3} needed for model {adapter.name!r}", "positions")
    peak_speed_data = float(speed.max())
    if not peak_speed_data > 0:
        raise DataError("the speed is zero throughout the segment: no movement", "positions")
    # The movement must lie inside the window: unless the duration is fixed or bounded, the
    # fit runs on (start_time, end_time) with start_time < peak < end_time inside the window.
    use_end = "duration" not in fixed and "duration" not in (bounds or {})
    inames = tuple("end_time" if (n == "duration" and use_end) else n for n in names)
    box = _bounds_for(adapter, inames, segment, grid, rate, bounds, use_end)

    # -------- starting values from the data
    # samples of the segment: a contiguous run (time is increasing)
    first = int(np.searchsorted(time, segment.onset, side="left"))
    last = int(np.searchsorted(time, segment.offset, side="right")) - 1
    has_inside = last >= first
    span = float(segment.offset - segment.onset)
    if last > first:
        v_in, t_in = speed[first:last + 1], time[first:last + 1]
        distance = float(np.dot(0.5 * (v_in[1:] + v_in[:-1]), t_in[1:] - t_in[:-1]))
    else:
        distance = 0.0
    if not distance > 0:
        distance = peak_speed_data * span / 1.875
    peak_fraction = (float(segment.peak_time) - float(segment.onset)) / span if span > 0 else 0.5
    shape0 = adapter.shape_guess(peak_fraction)
    shape0.update({k: v for k, v in initial.items() if k in adapter.shape_names})
    shape0.update({k: v for k, v in fixed.items() if k in adapter.shape_names})
    fraction, ratio = adapter.peak(shape0)
    amplitude0 = float(initial.get("amplitude", fixed.get("amplitude", distance / 0.97)))
    duration0 = float(initial.get("duration", fixed.get("duration",
                                                        ratio * amplitude0 / peak_speed_data)))
    start0 = float(initial.get("start_time", fixed.get(
        "start_time", float(segment.peak_time) - fraction * duration0)))
    start_values = {"start_time": start0, "duration": duration0, "amplitude": amplitude0,
                    "end_time": start0 + duration0}
    start_values.update(shape0)

    # -------- discrete shape parameters (minimum_time order): try every allowed value
    discrete_choices = [{}]
    for name in adapter.discrete:
        if name in fixed:
            value = _validation.integer(name, fixed[name], minimum=1)
            discrete_choices = [{name: value}]
        else:
            lo, hi = box[name]
            discrete_choices = [{name: k} for k in range(int(math.ceil(lo)), int(hi) + 1)]
            if not discrete_choices:
                raise InvalidArgumentError(f"bounds[{name!r}] holds no integer, got {box[name]}",
                                           "bounds")
    free = tuple(n for n in inames if n not in fixed and n not in adapter.discrete)
    # Jacobian of the internal parameters from the model's (start_time, duration, ...)
    jac_names = tuple(n for n in names if n not in adapter.discrete)
    jac_inames = tuple(n for n in inames if n not in adapter.discrete)
    kernel_shape = core_kernel_shape(adapter)
    transform = _jacobian_transform(jac_names, jac_inames, free, use_end) \
        if kernel_shape is None else None  # (the core's problem does it)
    for name in free:
        lo, hi = box[name]
        value = float(start_values[name])
        if not math.isfinite(value):
            value = 0.5 * (lo + hi) if math.isfinite(lo + hi) else 1.0
        width = (hi - lo) if math.isfinite(hi - lo) else max(abs(value), 1.0)
        start_values[name] = min(max(value, lo + 1e-6 * width), hi - 1e-6 * width)
    for name, value in fixed.items():
        if name in names:
            start_values[name] = float(value)

    if kernel_shape is None:
        speed_function = adapter.speed_function(grid, filter_)
    best = None
    for choice in discrete_choices:
        values = dict(start_values)
        values.update(choice)
        if kernel_shape is not None:
            # Beta family: the whole least-squares problem lives in the core; its methods
            # are the optimizer's callbacks (same values as the Python closures below)
            problem = _core.BetaSpeedProblem(
                np.ascontiguousarray(grid, dtype=np.float64),
                np.ascontiguousarray(speed, dtype=np.float64),
                None if all_usable else np.ascontiguousarray(usable),
                None if filter_ is None else filter_.sos,
                False if filter_ is None else bool(filter_.central),
                0 if filter_ is None else int(filter_.pad),
                [float(values[n]) for n in jac_inames], [jac_inames.index(n) for n in free],
                int(kernel_shape), bool(use_end), 1e3 * peak_speed_data)
            residual, free_jacobian = problem.residual, problem.jacobian
            evaluate_free = problem.evaluate

            def set_soft(flag, problem=problem):
                problem.soft = flag
        else:
            residual, free_jacobian, evaluate_free, set_soft = _python_problem(
                speed_function, values, free, use_end, adapter, grid, peak_speed_data,
                jac_names, all_usable, usable, speed, transform)

        x0 = np.array([values[n] for n in free], dtype=float)
        lower = np.array([box[n][0] for n in free], dtype=float)
        upper = np.array([box[n][1] for n in free], dtype=float)
        if free:
            try:
                with np.errstate(all="ignore"):
                    # Levenberg-Marquardt (MINPACK) without bounds first: fast, and the
                    # optimum is usually inside the box; otherwise trust-region reflective
                    # with the bounds from the same start.
                    solution = None
                    if len(free) <= speed.size and not force_bounded:
                        set_soft(True)
                        # scipy's MINPACK wrapper (the engine of least_squares(method="lm"),
                        # with less per-call overhead); column scaling as x_scale="jac"
                        x_lm, ier, text = _levenberg_marquardt(
                            residual, free_jacobian, x0, 1e-6, 1e-6, 100 * (len(free) + 1))
                        set_soft(False)
                        if 1 <= ier <= 4 and (x_lm > lower).all() and (x_lm < upper).all() \
                                and np.isfinite(evaluate_free(x_lm)[0]).all():
                            solution = OptimizeResult(x=x_lm, status=ier, message=str(text),
                                                      active_mask=np.zeros(len(free), int))
                    if solution is None:
                        solution = least_squares(
                            residual, x0, jac=free_jacobian,
                            bounds=(lower, upper), method="trf", x_scale="jac")
            except ReachplanError as error:
                raise DataError(f"model {adapter.name!r} cannot be fitted to this segment: "
                                f"{error}", "positions") from None
            x, status, message = solution.x, int(solution.status), str(solution.message)
            active = solution.active_mask
        else:
            x, status, message, active = x0, 1, "all parameters fixed", np.zeros(0)
        model_speed, jac = evaluate_free(x)
        # the parameters of the solution (as the callbacks saw them last)
        for name, v in zip(free, x.tolist()):
            values[name] = v
        if use_end:
            values["duration"] = values["end_time"] - values["start_time"]
        residual = model_speed - speed
        rss = float(residual @ residual)
        if not math.isfinite(rss):
            continue
        if best is None or rss < best[0]:
            best = (rss, dict(values), x, status, message, active, residual, model_speed, jac)
    if best is None:
        raise DataError(f"model {adapter.name!r}: the fit produced no finite result for this "
                        "segment", "positions")
    rss, values, x, status, message, active, residual, model_speed, jac = best
    notes = []

    # -------- standard errors of the speed-model parameters
    lags = int(math.ceil(rate / cutoff)) if cutoff else int(math.ceil(4 * (time.size / 100) ** (2 / 9)))
    cov = _hac_covariance(jac, residual, lags, covariance, notes, free,
                          _noise_model(operator, False) if covariance == "noise" else None)
    stderr = {n: 0.0 for n in names}
    for i, name in enumerate(free):
        stderr[name] = float(math.sqrt(cov[i, i])) if cov[i, i] >= 0 else math.nan
    if use_end:
        # duration = end_time - start_time (delta method)
        gradient = np.array([1.0 if n == "end_time" else -1.0 if n == "start_time" else 0.0
                             for n in free])
        variance = float(gradient @ cov @ gradient) if free else 0.0
        stderr["duration"] = math.sqrt(variance) if variance >= 0 else math.nan
    for name in adapter.discrete:
        stderr[name] = 0.0 if name in fixed else math.nan

    # -------- start and end positions: linear least squares on the positions
    shape = {n: values[n] for n in adapter.shape_names}
    s = (time - values["start_time"]) / values["duration"]
    p = adapter.profile(s, shape)
    design = np.empty((p.size, 2))
    design[:, 0] = 1.0 - p
    design[:, 1] = p
    coef = np.empty((2, dims))
    pos_err = np.zeros((2, dims))
    known = {k: np.broadcast_to(np.asarray(fixed[k], dtype=float), (dims,))
             for k in _POSITION_NAMES if k in fixed}
    target = positions.copy()
    regress = [i for i, k in enumerate(_POSITION_NAMES) if k not in known]
    for i, k in enumerate(_POSITION_NAMES):
        if k in known:
            coef[i] = known[k]
            target -= design[:, [i]] * known[k][None, :]
    position_correlation = _noise_model(operator, True) if covariance == "noise" else None
    if regress:
        sub = design[:, regress]
        normal = sub.T @ sub
        try:  # at most 2 unknowns per axis: the normal equations are fine and fast
            solved = np.linalg.solve(normal, sub.T @ target)
        except np.linalg.LinAlgError:
            solved, *_ = np.linalg.lstsq(sub, target, rcond=None)
        coef[regress] = solved
        pos_residual = target - sub @ solved
        if covariance == "noise" and isinstance(position_correlation, tuple):
            # same design and noise correlation on every axis: one sandwich, scaled per axis
            adjoint, noise_scale = position_correlation
            try:
                inverse = np.linalg.inv(normal)
            except np.linalg.LinAlgError:
                inverse = np.full((sub.shape[1], sub.shape[1]), np.nan)
            g = adjoint(sub)
            c = inverse @ (g.T @ g) @ inverse / noise_scale
            variance = (pos_residual * pos_residual).sum(axis=0) / max(sub.shape[0] - sub.shape[1], 1)
            pos_err[regress] = np.sqrt(np.maximum(c.diagonal(), 0))[:, None] * \
                np.sqrt(variance)[None, :]
        else:
            for d in range(dims):
                c = _hac_covariance(sub, pos_residual[:, d], lags, covariance, [], (),
                                    position_correlation)
                pos_err[regress, d] = np.sqrt(np.maximum(c.diagonal(), 0))
    fitted_positions = design @ coef
    position_residual = fitted_positions - positions
    start, end = coef[0], coef[1]

    # -------- goodness of fit and information criteria
    n = time.size
    k = len(free) + sum(1 for d in adapter.discrete if d not in fixed)
    deviation = speed - speed.sum() / speed.size  # = speed.mean()
    tss = float((deviation * deviation).sum())
    r_squared = 1.0 - rss / tss if tss > 0 else math.nan
    log_term = n * math.log(max(rss, 1e-300) / n)
    aic = log_term + 2 * k
    bic = log_term + k * math.log(n)
    rmse_speed = math.sqrt(rss / n)
    squared = (position_residual * position_residual).sum(axis=1)
    rmse_position = math.sqrt(float(squared.sum() / squared.size))  # mean

    def _on_bound(name, flag):
        lo, hi = box[name]
        value = values[name]
        tol = 1e-6 * max(abs(lo) if math.isfinite(lo) else 0.0,
                         abs(hi) if math.isfinite(hi) else 0.0, 1e-3)
        return flag != 0 or value - lo <= tol or hi - value <= tol

    at_bounds = tuple(name for name, a in zip(free, np.asarray(active).tolist())
                      if _on_bound(name, a))
    for name in at_bounds:
        notes.append(f"{name} = {values[name]:.4g} is at its bound {box[name]}: the optimum "
                     "lies beyond it (widen the bound or question the model)")
    for name in adapter.discrete:
        if name not in fixed and values[name] in box[name]:
            notes.append(f"{name} = {values[name]} is at the end of the range tried {box[name]}")
    converged = status > 0
    if not converged:
        notes.append(f"the optimizer did not converge: {message}")
    if math.isfinite(r_squared) and r_squared < 0.9:
        notes.append(f"poor fit: R^2 = {r_squared:.3f} < 0.9 (several submovements? wrong "
                     "segment? try another model or threshold)")
    distance_fit = _norm(end - start)
    if values["amplitude"] > 0 and abs(distance_fit - values["amplitude"]) > 0.15 * values["amplitude"]:
        notes.append(f"the path length from the speed ({values['amplitude']:.4g}) differs from "
                     f"the straight-line distance start-end ({distance_fit:.4g}) by more than "
                     "15 %: a curved path or a poor segment")
    for name, (lo, hi) in box.items():
        if name in fixed and name not in adapter.discrete and not lo <= float(fixed[name]) <= hi:
            notes.append(f"fixed {name} = {fixed[name]!r} lies outside its usual range {(lo, hi)}")

    # -------- the trajectory and kinematic summaries
    start_out = float(start[0]) if scalar else _readonly_vector(start)
    end_out = float(end[0]) if scalar else _readonly_vector(end)
    # built on first access of result.trajectory (the parameters are inside the bounds the
    # planning functions accept)
    trajectory = _TrajectorySpec(adapter.name, start_out if scalar else start.tolist(),
                                 end_out if scalar else end.tolist(), values["duration"],
                                 values["start_time"], dict(shape))
    fraction, ratio = adapter.peak(shape)
    params = {"start_time": values["start_time"], "duration": values["duration"],
              "amplitude": values["amplitude"], "start": start_out, "end": end_out}
    errors = {"start_time": stderr["start_time"], "duration": stderr["duration"],
              "amplitude": stderr["amplitude"],
              "start": float(pos_err[0, 0]) if scalar else _readonly_vector(pos_err[0]),
              "end": float(pos_err[1, 0]) if scalar else _readonly_vector(pos_err[1])}
    for name in adapter.shape_names:
        params[name] = int(values[name]) if name in adapter.discrete else float(values[name])
        errors[name] = stderr[name]
    data_distance = _norm(positions[last] - positions[first]) \
        if has_inside else math.nan
    peak_index = first + int(speed[first:last + 1].argmax()) if has_inside else \
        int(speed.argmax())
    segment_summary = {
        "duration": span,
        "distance": data_distance,
        "peak_speed": float(speed[peak_index]),
        "peak_time_fraction": (float(time[peak_index]) - float(segment.onset)) / span
        if span > 0 else math.nan,
        "vmax_t_over_l": float(speed[peak_index]) * span / data_distance
        if data_distance > 0 else math.nan,
    }
    return FitResult(
        model=adapter.name, params=params, stderr=errors, _trajectory=trajectory, time=time,
        speed=speed, fitted_speed=model_speed, residuals=residual, positions=positions,
        fitted_positions=fitted_positions, rmse_position=rmse_position, rmse_speed=rmse_speed,
        r_squared=r_squared, aic=aic, bic=bic, n_samples=n, n_parameters=k,
        converged=converged, at_bounds=at_bounds, fixed=tuple(fixed),
        peak_speed=values["amplitude"] / values["duration"] * ratio,
        peak_time_fraction=fraction, vmax_t_over_l=ratio, segment=segment,
        segment_summary=segment_summary, covariance=cov, free=free,
        bounds={k_: tuple(v) for k_, v in box.items()},
        initial={k_: float(v) for k_, v in start_values.items()}, message=message,
        warnings=tuple(notes), covariance_method=covariance, movement=movement)


def _norm(vector) -> float:
    """Euclidean norm of a 1-D float array, as numpy.linalg.norm computes it."""
    return math.sqrt(float(vector @ vector))


def _readonly_vector(values) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array
