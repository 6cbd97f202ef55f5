"""The self-collision model's pruned queries against the brute force, and the barrier's
Jacobian against Pink's and against finite differences."""

import numpy as np
import pink
import pinocchio as pin
import pytest
from pink.barriers import SelfCollisionBarrier

from exobench.retarget.self_collision import SelfCollisionModel
from exobench.retarget.self_collision_barrier import (
    DistanceConfiguration,
    WholeArraySelfCollisionBarrier,
)
from exobench.robot.standing_posture import solve_standing_posture


@pytest.fixture(scope="module")
def collisions(jvrc):
    return SelfCollisionModel(jvrc)


def _random_postures(jvrc, count, seed, spread=None):
    model = jvrc.pinocchio
    rng = np.random.default_rng(seed)
    rest = solve_standing_posture(jvrc).q
    for _ in range(count):
        q = rest.copy()
        if spread is None:
            q[7:] = rng.uniform(model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
        else:
            q[7:] = np.clip(
                q[7:] + rng.normal(0.0, spread, model.nq - 7),
                model.lowerPositionLimit[7:],
                model.upperPositionLimit[7:],
            )
        yield q


def _brute_force(collisions, q):
    pin.computeDistances(
        collisions.model, collisions.data, collisions.geometry, collisions.geometry_data, q
    )
    return np.array([r.min_distance for r in collisions.geometry_data.distanceResults])


def test_the_pruned_queries_agree_with_every_pair_queried(jvrc, collisions):
    for q in _random_postures(jvrc, 25, seed=1):
        exact = _brute_force(collisions, q)
        # GJK's tolerance differs a little between a batch and a single query.
        assert np.all(collisions.lower_bounds(q) <= exact + 1e-6)
        closest = collisions.closest(q)
        assert closest.distance_m == pytest.approx(exact.min(), abs=1e-6)
        near = collisions.distances(q, below_m=0.05)
        np.testing.assert_allclose(near[exact < 0.05], exact[exact < 0.05], atol=1e-6)
        assert np.all(near[exact >= 0.05] >= 0.05 - 1e-6)


def test_the_barrier_jacobian_is_pinks_and_matches_finite_differences(jvrc, collisions):
    model, geometry = jvrc.pinocchio, collisions.geometry

    def configuration(q, kind=DistanceConfiguration):
        return kind(
            model,
            model.createData(),
            q,
            collision_model=geometry,
            collision_data=geometry.createData(),
        )

    def distances(q):
        results = configuration(q).collision_data.distanceResults
        return np.array([r.min_distance for r in results])

    whole = WholeArraySelfCollisionBarrier(12, gain=50.0, d_min=0.01)
    plain = SelfCollisionBarrier(12, gain=50.0, d_min=0.01)
    checked = overlapping = 0
    # Some of the closest pairs overlap in these postures (checked below).
    for q in _random_postures(jvrc, 3, seed=2, spread=0.2):
        analytic = whole.compute_jacobian(configuration(q))
        reference = plain.compute_jacobian(configuration(q, pink.Configuration))
        # Pink's rows are d|w₁ − w₂| of the 12 closest pairs: the distance's gradient where the
        # hulls are apart, its opposite where they overlap (the distance is then −|w₁ − w₂|),
        # which the barrier's rows turn round.
        pairs = np.argpartition(-distances(q), -12)[-12:]
        sign = np.where(distances(q)[pairs] < 0.0, -1.0, 1.0)
        np.testing.assert_allclose(analytic, sign[:, None] * reference, atol=1e-12)
        numeric = np.zeros_like(analytic)
        coarse = np.zeros_like(analytic)
        for k in range(model.nv):
            for eps, out in ((1e-6, numeric), (1e-4, coarse)):
                step = np.zeros(model.nv)
                step[k] = eps
                plus = distances(pin.integrate(model, q, step))[pairs]
                minus = distances(pin.integrate(model, q, -step))[pairs]
                out[:, k] = (plus - minus) / (2 * eps)
        # Where nearest features switch (parallel faces of two hulls) the distance has a kink
        # and no derivative; finite differences at two step sizes disagree there.
        smooth = np.abs(numeric - coarse).max(axis=1) < 1e-4
        np.testing.assert_allclose(analytic[smooth], numeric[smooth], atol=1e-6)
        checked += int(smooth.sum())
        overlapping += int((smooth & (sign < 0)).sum())
    assert checked >= 15
    assert overlapping >= 1
