"""A declared device's forces against analytic truth: known strap forces at known anchors (a
frame's three on the trunk, a cuff's one on a thigh) and a probe's push elsewhere, their
generalized force built by finite differences of the anchors' positions (virtual work), must
come back as each attachment's net force and moment."""

from __future__ import annotations

import numpy as np
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.attachment_forces import DeclaredAttachment, attachment_forces
from tests.estimation.virtual_work import generalized_force, scrambled_posture, world_point

TRUNK_ANCHORS = ((-0.12, 0.08, 0.25), (-0.12, -0.08, 0.25), (-0.10, 0.0, 0.05))
CUFF_ANCHOR = ((0.07, 0.0, -0.18),)
PROBE_POINT = (0.0, 0.05, -0.1)  # in the left forearm's frame


@pytest.fixture(scope="module")
def bent(jvrc):
    return scrambled_posture(jvrc, 5)


def test_a_frames_wrench_and_a_cuffs_force_come_back_beside_a_probes_push(jvrc, bent):
    rng = np.random.default_rng(7)
    trunk_forces = [rng.normal(0.0, 60.0, 3) for _ in TRUNK_ANCHORS]
    cuff_force = rng.normal(0.0, 60.0, 3)
    probe_force = rng.normal(0.0, 20.0, 3)
    applied = [
        *(("WAIST_R_S", a, f) for a, f in zip(TRUNK_ANCHORS, trunk_forces, strict=True)),
        ("R_HIP_Y_S", CUFF_ANCHOR[0], cuff_force),
        ("L_ELBOW_P_S", PROBE_POINT, probe_force),
    ]
    residual = generalized_force(jvrc, bent, applied)
    data = jvrc.create_data()
    probe_world = world_point(jvrc, data, bent, "L_ELBOW_P_S", PROBE_POINT)
    weights = np.concatenate([np.full(3, 1.0), np.full(3, 1 / 0.3), np.full(jvrc.n_joints, 4.0)])
    frame = DeclaredAttachment(link="WAIST_R_S", anchors_m=TRUNK_ANCHORS)
    cuff = DeclaredAttachment(link="R_HIP_Y_S", anchors_m=CUFF_ANCHOR)
    assert frame.carries_moment and not cuff.carries_moment
    fit = attachment_forces(
        jvrc, data, bent, residual, weights, [frame, cuff], [("L_ELBOW_P_S", probe_world)]
    )
    assert [f.link for f in fit.forces] == ["WAIST_R_S", "R_HIP_Y_S"]
    trunk, thigh = fit.forces
    # The three forces explain the whole residual.
    np.testing.assert_allclose(fit.explained, residual, atol=1e-6)
    anchors = [world_point(jvrc, data, bent, "WAIST_R_S", a) for a in TRUNK_ANCHORS]
    np.testing.assert_allclose(trunk.point_m, np.mean(anchors, axis=0), atol=1e-12)
    np.testing.assert_allclose(trunk.force_N, np.sum(trunk_forces, axis=0), atol=1e-5)
    moment = sum(np.cross(a - trunk.point_m, f) for a, f in zip(anchors, trunk_forces, strict=True))
    np.testing.assert_allclose(trunk.moment_Nm, moment, atol=1e-5)
    np.testing.assert_allclose(thigh.force_N, cuff_force, atol=1e-5)
    np.testing.assert_array_equal(thigh.moment_Nm, np.zeros(3))


def test_a_frame_taken_for_one_force_splits_the_forces_wrongly(jvrc, bent):
    """The reason for the moment: three straps are not one force at their mean, and beside the
    cuff's the base rows pin down only the forces' sum."""
    straps = [np.array([80.0, 0.0, 40.0]), np.array([80.0, 0.0, 40.0]), np.array([0, 0, -60.0])]
    cuff_force = np.array([-60.0, 0.0, -30.0])
    applied = [("WAIST_R_S", a, f) for a, f in zip(TRUNK_ANCHORS, straps, strict=True)]
    residual = generalized_force(jvrc, bent, [*applied, ("R_HIP_Y_S", CUFF_ANCHOR[0], cuff_force)])
    weights = np.ones(jvrc.nv)
    data = jvrc.create_data()
    cuff = DeclaredAttachment(link="R_HIP_Y_S", anchors_m=CUFF_ANCHOR)
    single = DeclaredAttachment(
        link="WAIST_R_S", anchors_m=(tuple(np.mean(TRUNK_ANCHORS, axis=0)),)
    )
    wrench = DeclaredAttachment(link="WAIST_R_S", anchors_m=TRUNK_ANCHORS)
    truth = [np.sum(straps, axis=0), cuff_force]
    as_forces = attachment_forces(jvrc, data, bent, residual, weights, [single, cuff]).forces
    as_wrench = attachment_forces(jvrc, data, bent, residual, weights, [wrench, cuff]).forces
    worst = max(
        np.linalg.norm(f.force_N - t) / np.linalg.norm(t)
        for f, t in zip(as_forces, truth, strict=True)
    )
    assert worst > 0.1
    for found, force in zip(as_wrench, truth, strict=True):
        np.testing.assert_allclose(found.force_N, force, atol=1e-5)


def test_a_residual_of_the_wrong_size_is_refused(jvrc, bent):
    attachment = DeclaredAttachment(link="WAIST_R_S", anchors_m=CUFF_ANCHOR)
    with pytest.raises(InvalidParameterError, match="rows"):
        attachment_forces(
            jvrc, jvrc.create_data(), bent, np.zeros(3), np.ones(jvrc.nv), [attachment]
        )
