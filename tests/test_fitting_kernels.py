"""The Rust fitting kernels against independent implementations (scipy, mpmath)."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal, stats
from scipy.special import betainc

from reachplan import _core
from reachplan.exceptions import InvalidArgumentError


@settings(derandomize=True, deadline=None, max_examples=40)
@given(a=st.floats(1.0, 12.0), b=st.floats(1.0, 12.0), start=st.floats(-1.0, 1.0),
       duration=st.floats(0.05, 3.0), amplitude=st.floats(0.01, 2.0))
def test_beta_speed_matches_scipy_density(a, b, start, duration, amplitude):
    t = start + duration * np.linspace(-0.2, 1.2, 57)
    value, jac = _core.beta_speed_profile(t, start, duration, amplitude, a, b)
    s = (t - start) / duration
    inside = (s > 0) & (s < 1)
    expected = np.where(inside, amplitude / duration * stats.beta.pdf(np.clip(s, 1e-300, 1), a, b), 0.0)
    assert np.allclose(value, expected, rtol=1e-11, atol=1e-12 * amplitude / duration)
    assert jac.shape == (t.size, 5) and np.all(jac[~inside] == 0.0)


@pytest.mark.parametrize("a, b, s", [(2.3, 4.1, 0.27), (1.2, 7.5, 0.05), (6.0, 2.5, 0.9)])
def test_shape_derivatives_match_mpmath(a, b, s):
    # d/da and d/db of the density by 30-digit numerical differentiation (mpmath.diff)
    mpmath.mp.dps = 30
    pdf = lambda aa, bb: mpmath.mpf(s) ** (aa - 1) * (1 - mpmath.mpf(s)) ** (bb - 1) / mpmath.beta(aa, bb)  # noqa: E731
    da = float(mpmath.diff(lambda x: pdf(x, b), a))
    db = float(mpmath.diff(lambda x: pdf(a, x), b))
    _, jac = _core.beta_speed_profile(np.array([s]), 0.0, 1.0, 1.0, a, b)
    assert jac[0, 3] == pytest.approx(da, rel=1e-10)
    assert jac[0, 4] == pytest.approx(db, rel=1e-10)


def test_position_profile_matches_scipy_betainc():
    s = np.linspace(-0.5, 1.5, 401)
    for a, b in [(1.0, 1.0), (2.5, 3.5), (3.0, 3.0), (7.2, 1.3)]:
        assert np.allclose(_core.beta_position_profile(s, a, b), betainc(a, b, np.clip(s, 0, 1)),
                           rtol=1e-12, atol=1e-14)


def test_preprocessing_operator_equals_sosfiltfilt_in_the_interior():
    # The fused operator: Simpson's rule of the velocity (= central difference of positions)
    # and the zero-phase filter; compared with scipy on a long signal at rest at both ends.
    rate, cutoff = 200.0, 10.0
    sos = signal.butter(2, cutoff, fs=rate, output="sos")
    t = np.arange(0.0, 3.0, 1.0 / rate)
    s = np.clip((t - 1.0) / 0.6, 0, 1)
    position = s ** 3 * (10 - 15 * s + 6 * s * s)
    velocity = np.where((s > 0) & (s < 1), 30 * s ** 2 * (1 - s) ** 2 / 0.6, 0.0)
    reference = np.gradient(signal.sosfiltfilt(sos, position), 1.0 / rate)
    out = _core.apply_speed_operator(np.ascontiguousarray(velocity[:, None]),
                                     np.ascontiguousarray(sos), True, 400)
    interior = slice(100, -100)
    assert np.allclose(out[interior, 0], np.abs(reference[interior]), atol=1e-6)


def test_kernels_reject_bad_arguments():
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(InvalidArgumentError, match="a must be"):
        _core.beta_speed_profile(t, 0.0, 1.0, 1.0, 0.5, 2.0)
    with pytest.raises(InvalidArgumentError, match="duration"):
        _core.beta_speed_profile(t, 0.0, -1.0, 1.0, 2.0, 2.0)
    with pytest.raises(InvalidArgumentError):
        _core.beta_position_profile(t, 2.0, float("nan"))


def _iir_pass(sos, x):
    """Causal cascade of second-order sections (transposed direct form II, zero state),
    written out in NumPy."""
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
    # M^T of the noise covariance: zero padding, the zero-phase filter (its own adjoint), then
    # for speeds the central difference; against the IIR passes written out above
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
    out = _core.noise_adjoint(matrix, sos, pad, central)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)
    # the forward-backward pass is scipy's zero-phase filter once the tail has decayed
    assert np.allclose(signal.sosfiltfilt(sos, padded, axis=0, padlen=0)[:40 + 2 * margin],
                       filtered, atol=1e-9)


def _problem(model, values, free, use_end, t=None, observed=None, usable=None):
    t = np.linspace(0.0, 1.0, 120) if t is None else t
    observed = np.zeros(t.size if usable is None else int(usable.sum())) \
        if observed is None else observed
    return _core.BetaSpeedProblem(model, t, observed, usable, None, False, 0, values, free,
                                  use_end)


def test_speed_problem_columns_are_the_kernel_columns():
    # Beta profile, (start_time, end_time) parametrisation: duration = end - start, the
    # start_time column at fixed end_time is d/dt0 - d/dT; minimum effort: d/d order =
    # d/da + d/db. The residual is model minus observed at the usable samples only.
    t = np.linspace(0.0, 1.0, 120)
    observed = np.cos(t[::2])
    usable = np.zeros(t.size, dtype=bool)
    usable[::2] = True
    problem = _problem("beta_profile", [0.1, 0.9, 0.3, 2.0, 3.0], [0, 1, 2, 3, 4], True, t,
                       observed, usable)
    speed, jacobian = problem.evaluate(np.array([0.1, 0.9, 0.3, 2.0, 3.0]))
    value, columns = _core.beta_speed_profile(t[usable], 0.1, 0.8, 0.3, 2.0, 3.0)
    np.testing.assert_array_equal(speed, value)
    np.testing.assert_array_equal(problem.residual(np.array([0.1, 0.9, 0.3, 2.0, 3.0])),
                                  value - observed)
    np.testing.assert_array_equal(jacobian[:, 0], columns[:, 0] - columns[:, 1])
    np.testing.assert_array_equal(jacobian[:, 1:], columns[:, 1:])
    effort = _problem("minimum_effort", [0.1, 0.8, 0.3, 3.5], [3, 1], False)
    _, jac = effort.evaluate(np.array([3.5, 0.8]))
    _, columns = _core.beta_speed_profile(np.linspace(0.0, 1.0, 120), 0.1, 0.8, 0.3, 3.5, 3.5)
    np.testing.assert_array_equal(jac[:, 0], columns[:, 3] + columns[:, 4])
    np.testing.assert_array_equal(jac[:, 1], columns[:, 1])


def test_speed_problem_errors_name_the_parameter():
    problem = _problem("beta_profile", [0.1, 0.9, 1.0, 2.0, 3.0], [0, 1, 2, 3, 4], True)
    with pytest.raises(InvalidArgumentError, match="a must be a finite real number >= 1, got 0.5"):
        problem.residual(np.array([0.1, 0.9, 1.0, 0.5, 3.0]))
    with pytest.raises(InvalidArgumentError, match="duration must be positive"):
        problem.jacobian(np.array([0.5, 0.4, 1.0, 2.0, 3.0]))
    with pytest.raises(InvalidArgumentError, match="model must be one of the Beta-family"):
        _problem("beta", [0.1, 0.9, 1.0, 2.0, 3.0], [0], True)
    with pytest.raises(InvalidArgumentError, match="observed must be one speed per usable"):
        _problem("minimum_jerk", [0.1, 0.9, 1.0], [0], True, observed=np.zeros(3))
    with pytest.raises(InvalidArgumentError, match="free must be distinct parameter indices"):
        _problem("minimum_jerk", [0.1, 0.9, 1.0], [0, 3], True)
    with pytest.raises(InvalidArgumentError, match="sos must be"):
        _core.BetaSpeedProblem("minimum_jerk", np.zeros(3), np.zeros(3), None, np.ones((1, 5)),
                               True, 0, [0.1, 0.9, 1.0], [0], True)


def _noisy_beta_speed(seed=5):
    t = np.linspace(0.0, 1.0, 230)
    truth = np.array([0.2, 0.8, 0.3, 2.5, 3.5])  # start_time, end_time, amplitude, a, b
    observed = _core.beta_speed_profile(t, 0.2, 0.6, 0.3, 2.5, 3.5)[0] + \
        np.random.default_rng(seed).normal(0.0, 0.01, t.size)
    return t, observed, truth


@pytest.mark.parametrize("start, method", [
    ([0.19, 0.84, 0.28, 2.2, 3.1], "lm"),    # near the optimum: Levenberg-Marquardt suffices
    ([0.18, 0.85, 0.25, 3.0, 3.0], "trf"),   # LM steps to b < 1 on the way: bounded method
])
def test_solve_recovers_known_parameters(start, method):
    from reachplan.fitting.optimisation import solve

    t, observed, truth = _noisy_beta_speed()
    problem = _core.BetaSpeedProblem("beta_profile", t, observed, None, None, False, 0,
                                     list(start), [0, 1, 2, 3, 4], True)
    lower = np.array([-1.0, 0.3, 0.0, 1.0, 1.0])
    upper = np.array([0.5, 2.0, np.inf, 50.0, 50.0])
    solution = solve(problem, np.array(start), lower, upper, t.size)
    assert solution.method == method and solution.status > 0
    assert np.all(solution.x > lower) and np.all(solution.x < upper)
    # within a few standard errors of the truth (noise 0.01 m/s on a 0.75 m/s peak)
    np.testing.assert_allclose(solution.x, truth, rtol=0.08)
    residual = problem.residual(solution.x)
    assert residual @ residual < 1.1 * 230 * 0.01 ** 2
