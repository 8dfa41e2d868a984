"""plan_batch: many plans of one structure at once, against single plans and eq. 30."""

import numpy as np
import pytest

import reachplan as rp


def test_batch_matches_equation_30_and_single_plans():
    rng = np.random.default_rng(3)
    count = 500
    distance = rng.uniform(0.05, 0.5, count)
    duration = rng.uniform(0.2, 1.0, count)
    wbar = rng.choice([0.0, 1.0, 6.0, 12.0, 60.0, 1000.0, np.inf], count)
    entry = rp.weighted(0.0, normalized_weight=wbar)
    batch = rp.plan_batch(0.0, distance, duration, order=3, initial=[0.0, entry], final=[0.0, entry])
    assert len(batch) == count and batch.coefficients.shape == (count, 6)
    # Absolute times t, the same for every plan (the (t, nu) convention of every curve):
    # s = t / T_k per plan, and the boundary state beyond each plan's end.
    t = np.linspace(0.0, 1.0, 41)
    s = np.clip(t[None, :] / duration[:, None], 0.0, 1.0)
    w = wbar[:, None]
    # Eq. 30 in normalised time, with wbar -> inf the minimum-jerk quintic.
    with np.errstate(invalid="ignore"):
        exact = np.where(
            np.isinf(w), s**3 * (10 - 15 * s + 6 * s**2),
            s**2 * (30 + 10 * w * s - 15 * (2 + w) * s**2 + 6 * (2 + w) * s**3)
            / (12 + np.where(np.isinf(w), 0, w)))
    assert np.max(np.abs(batch(t) - distance[:, None] * exact)) <= 1e-12
    # Peak velocity at the middle, for one common duration.
    common = rp.plan_batch(0.0, distance, 0.5, order=3, initial=[0.0, entry], final=[0.0, entry])
    velocity = common(0.25, nu=1)[:, 0]
    with np.errstate(invalid="ignore"):
        peak = np.where(np.isinf(wbar), 15 / 8, 15 * (wbar + 10) / (8 * (wbar + 12)))
    assert np.max(np.abs(velocity - peak * distance / 0.5)) <= 1e-12 * np.max(distance / 0.5)
    with np.errstate(invalid="ignore"):
        cost = np.where(np.isinf(wbar), 360.0, 360 * (wbar + 2) / (wbar + 12))
    assert np.allclose(batch.cost, cost * distance**2 * duration**-5, rtol=1e-12, atol=0)
    assert np.array_equal(batch.boundary_weights["initial[1]"], wbar)
    for k in (0, 7, count - 1):
        single = batch.trajectory(k)
        assert single.parameters == batch.parameters(k)
        times = np.linspace(-0.1, 1.2, 27) * duration[k]
        assert np.max(np.abs(single(times, 2) - batch(times, 2)[k])) <= 1e-9 * distance[k] / duration[k] ** 2
        assert single.cost() == pytest.approx(batch.cost[k], rel=1e-12)


def test_batch_general_structure_matches_minimum_effort():
    rng = np.random.default_rng(5)
    count = 40
    start = rng.uniform(-1, 1, count)
    velocity_target = rng.uniform(-1, 1, count)
    weight = 10 ** rng.uniform(-2, 2, count)
    duration = rng.uniform(0.3, 2.0, count)
    batch = rp.plan_batch(start, 1.0, duration, order=5,
                          initial=[rp.weighted(velocity_target, weight), rp.natural, 0.0],
                          final=[0.0, rp.natural, rp.natural, rp.weighted(0.0, 3.0)])
    for k in range(0, count, 7):
        single = rp.minimum_effort(start[k], 1.0, duration[k], order=5,
                                   initial=[rp.weighted(velocity_target[k], weight[k]), rp.natural, 0.0],
                                   final=[0.0, rp.natural, rp.natural, rp.weighted(0.0, 3.0)])
        t = np.linspace(0, duration[k], 11)
        assert np.max(np.abs(single(t) - batch.trajectory(k)(t))) <= 1e-13
        assert single.cost() == pytest.approx(batch.cost[k], rel=1e-13)
    assert batch.coefficients.flags.writeable is False
    with pytest.raises(AttributeError):
        batch.order = 4


def test_a_plan_does_not_depend_on_the_plans_beside_it():
    # Plans are solved several at a time; each plan's numbers must be the ones it gets alone,
    # also next to plans that fail the fast kernel's estimate and take the general solver
    # (those, the durations of 4e3 and 9e3 s, are solved in the formulation of the batch's
    # first plan, and alone in their own: not compared here).
    rng = np.random.default_rng(11)
    count = 203  # not a multiple of the lane count: the last plans are solved one at a time
    duration = rng.uniform(0.2, 1.0, count)
    duration[[1, 6, 50, 202]] = [4e3, 1e-3, 9e3, 2e-3]
    weight = 10 ** rng.uniform(-3, 3, count)
    arguments = dict(order=4, initial=[0.0, rp.weighted(0.0, weight), rp.natural],
                     final=[rp.weighted(0.5, weight[::-1]), 0.0, 0.0])
    start = rng.uniform(-1, 1, count)
    batch = rp.plan_batch(start, 1.0, duration, **arguments)
    for k in set(range(count)) - {1, 50}:
        alone = rp.plan_batch(start[k], 1.0, duration[k], order=4,
                              initial=[0.0, rp.weighted(0.0, weight[k]), rp.natural],
                              final=[rp.weighted(0.5, weight[::-1][k]), 0.0, 0.0])
        assert np.array_equal(alone.coefficients[0], batch.coefficients[k])
        assert alone.cost[0] == batch.cost[k] and alone.condition[0] == batch.condition[k]
