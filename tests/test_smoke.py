"""Smoke test of the package layout: the compiled core is importable and the public API
is what ``__all__`` says."""

import reachplan


def test_public_api_is_importable():
    for name in reachplan.__all__:
        assert hasattr(reachplan, name), name


def test_minimum_jerk_midpoint_velocity_is_15_over_8():
    reach = reachplan.minimum_jerk(0.0, 2.0, 4.0)
    assert abs(reach(2.0, 1) - 15 / 8 * 2.0 / 4.0) < 1e-15
