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
