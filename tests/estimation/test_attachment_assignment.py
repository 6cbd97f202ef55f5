"""`assign_attachments` against analytic residuals (virtual work of known forces): contacts the
search put on the hip rolls' links above the declared cuffs move to the thighs together and
take the cuffs' forces; a push elsewhere on the tree, or one no declared link explains, keeps
its link."""

from __future__ import annotations

import numpy as np
import pytest

from exobench.estimation.contact.attachment_assignment import anchor_normal, assign_attachments
from exobench.estimation.contact.attachment_forces import DeclaredAttachment
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.estimation.contact.multi_contact import LocatedContact
from tests.estimation.virtual_work import generalized_force, scrambled_posture, world_point

TRUNK_ANCHORS = ((-0.095, -0.12, 0.32), (-0.095, 0.12, 0.32), (-0.095, 0.0, 0.08))
CUFF = (0.085, 0.0, -0.2)
ATTACHMENTS = (
    DeclaredAttachment(link="WAIST_R_S", anchors_m=TRUNK_ANCHORS),
    DeclaredAttachment(link="R_HIP_Y_S", anchors_m=(CUFF,)),
    DeclaredAttachment(link="L_HIP_Y_S", anchors_m=(CUFF,)),
)


@pytest.fixture(scope="module")
def setting(jvrc):
    q = scrambled_posture(jvrc, 21, spread_rad=0.1)
    rng = np.random.default_rng(4)
    straps = [("WAIST_R_S", a, rng.normal(0.0, 80.0, 3)) for a in TRUNK_ANCHORS]
    cuffs = {side: np.array([-110.0, 0.0, -70.0]) + rng.normal(0.0, 5.0, 3) for side in "RL"}
    applied = [*straps, *((f"{s}_HIP_Y_S", CUFF, f) for s, f in cuffs.items())]
    meshes = LinkMeshes(jvrc)
    normals = {
        a.link: anchor_normal(jvrc, meshes, a.link, np.mean(a.anchors_m, axis=0))
        for a in ATTACHMENTS
    }
    weights = np.concatenate([np.full(3, 1.0), np.full(3, 1 / 0.3), np.full(jvrc.n_joints, 4.0)])
    return q, applied, cuffs, normals, weights


def _found(jvrc, q, link, local, force=(0.0, 0.0, 0.0), limb=""):
    point = world_point(jvrc, jvrc.create_data(), q, link, local)
    return LocatedContact(link, point, np.array([1.0, 0.0, 0.0]), np.asarray(force), limb)


def test_cuffs_found_on_the_hip_rolls_move_to_their_thighs_together(jvrc, setting):
    q, applied, cuffs, normals, weights = setting
    residual = generalized_force(jvrc, q, applied)
    # The search's contacts: the trunk right, each cuff on its hip roll's link, near the hip.
    found = [
        _found(jvrc, q, "WAIST_R_S", (-0.1, 0.0, 0.2), limb="waist"),
        _found(jvrc, q, "R_HIP_R_S", (0.05, 0.0, 0.0), limb="right_leg"),
        _found(jvrc, q, "L_HIP_R_S", (0.05, 0.0, 0.0), limb="left_leg"),
    ]
    placed = assign_attachments(
        jvrc, jvrc.create_data(), q, residual, weights, ATTACHMENTS, found, normals, 1.0
    )
    by_link = {c.link: c for c in placed}
    assert set(by_link) == {"WAIST_R_S", "R_HIP_Y_S", "L_HIP_Y_S"}
    for side, force in cuffs.items():
        contact = by_link[f"{side}_HIP_Y_S"]
        np.testing.assert_allclose(contact.force_N, force, atol=1e-4)
        anchor = world_point(jvrc, jvrc.create_data(), q, f"{side}_HIP_Y_S", CUFF)
        np.testing.assert_allclose(contact.point_m, anchor, atol=1e-12)
        assert contact.limb == f"{'right' if side == 'R' else 'left'}_leg"
        assert abs(np.linalg.norm(contact.normal) - 1.0) < 1e-9
    trunk = np.sum([f for link, _, f in applied if link == "WAIST_R_S"], axis=0)
    np.testing.assert_allclose(by_link["WAIST_R_S"].force_N, trunk, atol=1e-4)
    # Strongest first.
    sizes = [np.linalg.norm(c.force_N) for c in placed]
    assert sizes == sorted(sizes, reverse=True)


def test_a_push_elsewhere_or_one_no_attachment_explains_keeps_its_link(jvrc, setting):
    q, applied, _, normals, weights = setting
    # The right cuff is not worn; a probe pushes the left forearm and another the pelvis's side.
    probe = ("L_ELBOW_P_S", (0.0, 0.05, -0.1), np.array([0.0, -20.0, 5.0]))
    side_push = ("PELVIS_S", (0.0, -0.12, 0.0), np.array([0.0, 60.0, 0.0]))
    worn = [a for a in applied if a[0] != "R_HIP_Y_S"]
    residual = generalized_force(jvrc, q, [*worn, probe, side_push])
    found = [
        _found(jvrc, q, "WAIST_R_S", (-0.1, 0.0, 0.2), limb="waist"),
        _found(jvrc, q, "L_HIP_Y_S", CUFF, limb="left_leg"),
        _found(jvrc, q, probe[0], probe[1], probe[2], limb="left_arm"),
        _found(jvrc, q, side_push[0], side_push[1], side_push[2], limb="torso"),
    ]
    placed = assign_attachments(
        jvrc, jvrc.create_data(), q, residual, weights, ATTACHMENTS, found, normals, 1.0
    )
    links = {c.link for c in placed}
    # The forearm is on no declared link's branch; the pelvis is, above the free right cuff,
    # but the cuff's force at its anchor does not explain a push on the pelvis's side.
    assert links == {"WAIST_R_S", "L_HIP_Y_S", "L_ELBOW_P_S", "PELVIS_S"}
    forearm = next(c for c in placed if c.link == "L_ELBOW_P_S")
    np.testing.assert_array_equal(forearm.force_N, probe[2])  # the search's own force
