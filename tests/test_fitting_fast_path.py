"""The fit's fast paths give the same numbers as the straightforward ones, bit for bit.

- Beta-family models (minimum jerk, minimum effort, beta) run their least-squares problem
  in the core (``_core.BetaSpeedProblem``: its methods are MINPACK's callbacks). The same
  adapter with ``kernel_shape = None`` runs the generic Python callbacks (model speed and
  Jacobian from ``speed_function``, ``@ transform``), the reference here.
- MINPACK's lmder is called directly (``_levenberg_marquardt``); the reference is
  ``scipy.optimize.leastsq`` with ``full_output=True``.
- The noise adjoint M^T (zero padding, zero-phase filter, central difference) is one core
  call; the reference is scipy's ``sosfiltfilt``-equivalent IIR passes written out in NumPy.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal
from scipy.optimize import leastsq

import reachplan as rp
from reachplan.fitting import core
from reachplan.fitting.models import Beta, MinimumEffort, MinimumJerk
from reachplan.fitting.synthetic import synthetic_recording


class _PythonBeta(Beta):
    kernel_shape = None


class _PythonMinimumEffort(MinimumEffort):
    kernel_shape = None


class _PythonMinimumJerk(MinimumJerk):
    kernel_shape = None


_PYTHON = {"beta": _PythonBeta(), "minimum_effort": _PythonMinimumEffort(),
           "minimum_jerk": _PythonMinimumJerk()}


def _recording(seed):
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(1.5, 4.0), rng.uniform(2.0, 6.0)
    duration, amplitude = rng.uniform(0.3, 0.9), rng.uniform(0.1, 0.4)
    direction = rng.normal(size=3)
    start = rng.normal(0.0, 0.1, 3)
    end = start + amplitude * direction / np.linalg.norm(direction)
    trajectory = rp.beta_profile(start, end, duration, a=a, b=b,
                                 start_time=rng.uniform(0.5, 1.0))
    return synthetic_recording(trajectory, rate=200.0, noise=0.0002, rng=rng)


def _same(r1, r2):
    for name in ("time", "speed", "fitted_speed", "residuals", "positions",
                 "fitted_positions", "covariance"):
        np.testing.assert_array_equal(getattr(r1, name), getattr(r2, name), err_msg=name)
    for field in ("params", "stderr", "initial", "segment_summary"):
        m1, m2 = getattr(r1, field), getattr(r2, field)
        assert m1.keys() == m2.keys()
        for key in m1:
            np.testing.assert_array_equal(m1[key], m2[key], err_msg=f"{field}[{key}]")
    for name in ("rmse_position", "rmse_speed", "r_squared", "aic", "bic", "peak_speed",
                 "message", "warnings", "at_bounds", "free", "converged"):
        assert getattr(r1, name) == getattr(r2, name) or (
            np.isnan(getattr(r1, name)) and np.isnan(getattr(r2, name))), name


CASES = [
    ("beta", {}), ("beta", {"filter_model": False}), ("beta", {"covariance": "hac"}),
    ("beta", {"fixed": {"duration": 0.5}}), ("beta", {"fixed": {"a": 2.0, "start_time": 0.7}}),
    ("beta", {"force_bounded": True}), ("minimum_jerk", {}), ("minimum_effort", {}),
    ("minimum_effort", {"covariance": "classic"}),
]


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("model,options", CASES)
def test_core_problem_equals_python_callbacks(seed, model, options):
    t, x = _recording(seed)
    kinematics, segments = rp.find_movements(t, x)
    segment = max((s for s in segments if s.accepted), key=lambda s: s.peak_speed)
    fast = rp.fit_segment(kinematics, segment, model=model, **options)
    reference = rp.fit_segment(kinematics, segment, model=_PYTHON[model], **options)
    _same(fast, reference)


def test_core_problem_with_missing_samples_equals_python_callbacks():
    import dataclasses

    t, x = _recording(4)
    kinematics, segments = rp.find_movements(t, x)
    segment = max((s for s in segments if s.accepted), key=lambda s: s.peak_speed)
    speed = np.array(kinematics.speed, dtype=float)
    inside = np.nonzero((kinematics.time > segment.onset) & (kinematics.time < segment.offset))[0]
    speed[inside[::17]] = np.nan  # unusable samples inside the window
    holed = dataclasses.replace(kinematics, speed=speed)
    fast = rp.fit_segment(holed, segment, model="beta")
    reference = rp.fit_segment(holed, segment, model=_PYTHON["beta"])
    assert fast.n_samples < len(rp.fit_segment(kinematics, segment, model="beta").time)
    _same(fast, reference)


def test_subclass_with_its_own_speed_model_keeps_the_python_path():
    from reachplan.fitting.models import core_kernel_shape

    class Scaled(Beta):
        def speed_function(self, t, operator=None):
            inner = super().speed_function(t, operator)
            return lambda *args: tuple(2.0 * v for v in inner(*args))

    assert core_kernel_shape(Beta()) == 2 and core_kernel_shape(MinimumJerk()) == 0
    assert core_kernel_shape(Scaled()) is None and core_kernel_shape(_PythonBeta()) is None
    t, x = _recording(7)
    kinematics, segments = rp.find_movements(t, x)
    segment = max((s for s in segments if s.accepted), key=lambda s: s.peak_speed)
    plain = rp.fit_segment(kinematics, segment, model="beta")
    scaled = rp.fit_segment(kinematics, segment, model=Scaled())
    assert abs(scaled.params["amplitude"] - 0.5 * plain.params["amplitude"]) < \
        1e-3 * plain.params["amplitude"]


def test_core_problem_soft_domain_and_errors():
    t = np.linspace(0.0, 1.0, 50)
    observed = np.zeros(50)
    problem = rp._core.BetaSpeedProblem(t, observed, None, None, False, 0,
                                        [0.1, 0.9, 1.0, 2.0, 3.0], [0, 1, 2, 3, 4], 2, True,
                                        7.0)
    bad = np.array([0.1, 0.9, 1.0, 0.5, 3.0])  # a < 1: outside the model's domain
    with pytest.raises(rp.exceptions.InvalidArgumentError, match="a must be"):
        problem.residual(bad)
    problem.soft = True
    np.testing.assert_array_equal(problem.residual(bad + 1e-3 * np.array([0, 0, 0, 0, 1])),
                                  np.full(50, 7.0))
    value, jacobian = problem.evaluate(np.array([0.1, 0.9, 1.0, 2.0, 3.0]))
    direct, columns = rp._core.beta_speed_profile(t, 0.1, 0.8, 1.0, 2.0, 3.0)
    np.testing.assert_array_equal(value, direct)
    np.testing.assert_array_equal(jacobian[:, 0], columns[:, 0] - columns[:, 1])
    np.testing.assert_array_equal(jacobian[:, 1:], columns[:, 1:])


def test_levenberg_marquardt_equals_leastsq():
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 1.0, 120)
    observed = rp._core.beta_speed_profile(t, 0.2, 0.6, 0.3, 2.5, 3.5)[0] + \
        rng.normal(0.0, 0.01, t.size)
    for x0 in ([0.18, 0.85, 0.25, 3.0, 3.0], [0.25, 0.75, 0.4, 2.0, 4.0]):
        p1 = rp._core.BetaSpeedProblem(t, observed, None, None, False, 0, list(x0),
                                       [0, 1, 2, 3, 4], 2, True, 1.0)
        p2 = rp._core.BetaSpeedProblem(t, observed, None, None, False, 0, list(x0),
                                       [0, 1, 2, 3, 4], 2, True, 1.0)
        x, ier, message = core._levenberg_marquardt(p1.residual, p1.jacobian,
                                                    np.array(x0), 1e-6, 1e-6, 600)
        ref, _, _, ref_message, ref_ier = leastsq(p2.residual, np.array(x0), Dfun=p2.jacobian,
                                                  full_output=True, ftol=1e-6, xtol=1e-6,
                                                  maxfev=600)
        np.testing.assert_array_equal(x, ref)
        assert (ier, message) == (ref_ier, ref_message)


def _iir_pass(sos, x):
    """Causal cascade of second-order sections (transposed direct form II, zero state)."""
    y = x.copy()
    for b0, b1, b2, _, a1, a2 in sos:
        z1 = np.zeros(x.shape[1])
        z2 = np.zeros(x.shape[1])
        for i in range(y.shape[0]):
            u = y[i].copy()
            out = b0 * u + z1
            z1 = b1 * u - a1 * out + z2
            z2 = b2 * u - a2 * out
            y[i] = out
    return y


@pytest.mark.parametrize("central", [True, False])
def test_noise_adjoint_is_padding_filter_and_difference(central):
    rate, cutoff = 200.0, 10.0
    sos = np.ascontiguousarray(signal.butter(2, cutoff, fs=rate, output="sos"))
    pad = 60
    matrix = np.random.default_rng(6).normal(size=(40, 3))
    margin = pad + 2
    padded = np.zeros((40 + 2 * margin + pad, 3))
    padded[margin:margin + 40] = matrix
    filtered = _iir_pass(sos, padded)
    filtered = _iir_pass(sos, filtered[::-1])[::-1][:40 + 2 * margin]
    expected = filtered
    if central:
        expected = np.zeros_like(filtered)
        expected[1:-1] = 0.5 * (filtered[2:] - filtered[:-2])
    out = rp._core.noise_adjoint(matrix, sos, pad, central)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)
    # the forward-backward pass is scipy's zero-phase filter once the tail has decayed
    assert np.allclose(signal.sosfiltfilt(sos, padded, axis=0, padlen=0)[:40 + 2 * margin],
                       filtered, atol=1e-9)
