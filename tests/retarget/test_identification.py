"""Morphing and motion identified together: the round trip through a stretched JVRC-1."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import RetargetError
from exobench.retarget.identification import identify_morphing
from tests.retarget.helpers import (
    JVRC1_LANDMARKS,
    JVRC1_SEGMENTS,
    TRUE_SCALES,
    known_motion,
    observed_joints,
    stretched_markers,
)


@pytest.fixture(scope="module")
def round_trip(jvrc):
    q_true = known_motion(jvrc, frames=80)
    sites, markers = stretched_markers(jvrc, q_true)
    q0 = pin.neutral(jvrc.pinocchio)
    q0[:3] = [0.0, 0.0, 0.8]
    result = identify_morphing(jvrc.pinocchio, sites, JVRC1_SEGMENTS, markers, q0, JVRC1_LANDMARKS)
    return q_true, markers, result


def test_round_trip_recovers_scales_and_joint_angles(jvrc, round_trip):
    q_true, _, result = round_trip
    for segment in JVRC1_SEGMENTS:
        expected = TRUE_SCALES.get(segment.name, 1.0)
        assert result.morphing.scales[segment.name] == pytest.approx(expected, rel=0.01)
    joints = observed_joints(jvrc)
    error = np.degrees(result.fit.q[:, 7:] - q_true[:, 7:])[:, joints]
    assert np.sqrt(np.mean(error**2)) <= 0.5
    assert result.marker_rms_m < 1e-4
    # Gauss–Newton on the whole problem: the RMS falls at every step.
    assert all(
        b <= a + 1e-9 for a, b in zip(result.rms_history_m, result.rms_history_m[1:], strict=False)
    )


def test_missing_samples_drop_out(jvrc, round_trip):
    q_true, markers, _ = round_trip
    holed = markers.copy()
    rng = np.random.default_rng(5)
    holed[rng.uniform(size=holed.shape[:2]) < 0.1] = np.nan
    sites, _ = stretched_markers(jvrc, q_true[:1])
    q0 = pin.neutral(jvrc.pinocchio)
    q0[:3] = [0.0, 0.0, 0.8]
    result = identify_morphing(jvrc.pinocchio, sites, JVRC1_SEGMENTS, holed, q0, JVRC1_LANDMARKS)
    for name, expected in TRUE_SCALES.items():
        assert result.morphing.scales[name] == pytest.approx(expected, rel=0.01)
    assert np.isnan(result.fit.residuals_m).sum() == np.isnan(holed[:, :, 0]).sum()


def test_bad_marker_arrays_are_refused(jvrc):
    sites, markers = stretched_markers(jvrc, known_motion(jvrc, frames=3))
    q0 = pin.neutral(jvrc.pinocchio)
    with pytest.raises(RetargetError, match="frames x"):
        identify_morphing(
            jvrc.pinocchio, sites, JVRC1_SEGMENTS, markers[:, :5], q0, JVRC1_LANDMARKS
        )
    with pytest.raises(RetargetError, match="no marker position"):
        identify_morphing(
            jvrc.pinocchio,
            sites,
            JVRC1_SEGMENTS,
            np.full_like(markers, np.nan),
            q0,
            JVRC1_LANDMARKS,
        )


def test_gauss_newton_step_equals_the_dense_normal_equations(jvrc):
    """The eliminated, stacked step against the whole normal matrix assembled and solved."""
    from exobench.retarget.identification import PriorWeights, _Problem
    from exobench.retarget.morphed_model import MorphedModel, Morphing, nominal_offsets

    model = jvrc.pinocchio
    q_true = known_motion(jvrc, frames=5)
    sites, markers = stretched_markers(jvrc, q_true)
    rng = np.random.default_rng(3)
    markers[rng.uniform(size=markers.shape[:2]) < 0.15] = np.nan  # missing samples drop out
    rest = pin.neutral(model)[7:]
    problem = _Problem(model, sites, JVRC1_SEGMENTS, JVRC1_LANDMARKS, markers, rest, PriorWeights())
    scales = {segment.name: 1.02 for segment in JVRC1_SEGMENTS}
    values = problem.unknowns(
        Morphing(scales, nominal_offsets(sites, JVRC1_LANDMARKS, JVRC1_SEGMENTS, scales))
    )
    q = np.array([pin.integrate(model, q_t, rng.normal(0.0, 0.02, model.nv)) for q_t in q_true])
    new_q, new_values = problem.gauss_newton_step(q, values)

    # Dense: every frame's marker rows and the morphing's columns in one matrix.
    frames, nv, n_seg = q.shape[0], model.nv, len(JVRC1_SEGMENTS)
    unknowns = frames * nv + values.size
    h, g = np.zeros((unknowns, unknowns)), np.zeros(unknowns)
    morphed = MorphedModel(model, JVRC1_SEGMENTS, sites, problem.morphing(values))
    for t in range(frames):
        positions, jacobians = morphed.marker_jacobians(q[t])
        _, stretch, rotation = problem.terms(q[t])
        for m in np.flatnonzero(np.all(np.isfinite(markers[t]), axis=1)):
            rows = np.zeros((3, unknowns))
            rows[:, t * nv : (t + 1) * nv] = jacobians[m]
            rows[:, frames * nv : frames * nv + n_seg] = stretch[m]
            offset = frames * nv + n_seg + 3 * m
            rows[:, offset : offset + 3] = rotation[m]
            h += rows.T @ rows
            g += rows.T @ (markers[t, m] - positions[m])
        block = slice(t * nv + 6, (t + 1) * nv)
        weight = problem.weights.rest_posture_m2_per_rad2
        h[block, block] += weight * np.eye(nv - 6)
        g[block] += weight * (rest - q[t, 7:])
        h[t * nv : (t + 1) * nv, t * nv : (t + 1) * nv] += 1e-9 * np.eye(nv)
    prior_h, prior_g = problem.prior_normal_equations(values)
    h[frames * nv :, frames * nv :] += prior_h
    g[frames * nv :] += prior_g
    step = np.linalg.solve(h, g)

    np.testing.assert_allclose(new_values, values + step[frames * nv :], atol=1e-9)
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    for t in range(frames):
        expected = pin.integrate(model, q[t], step[t * nv : (t + 1) * nv])
        expected[7:] = np.clip(expected[7:], lower, upper)
        np.testing.assert_allclose(new_q[t], expected, atol=1e-9)
