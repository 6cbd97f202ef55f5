"""`contact_observability` against independent truth: the observation Jacobian against finite
differences of virtual work (points nudged by the velocity coordinates, the contact point slid
on its tangent plane), the rank of two forces on one rigid link against the analytic squeeze
they hide, and the lumbar device's arrangement against the count of its loaded rows."""

from __future__ import annotations

import numpy as np
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.observability import (
    POINT_SCALE_M,
    ContactUnknowns,
    contact_observability,
    observation_jacobian,
)
from exobench.estimation.contact.surface_samples import tangent_basis
from exobench.experiments.contact_run import _bent
from tests.estimation.virtual_work import generalized_force, scrambled_posture, world_point

# JVRC-1's fitted lumbar device: the back frame's three straps on the trunk, a cuff per thigh.
TRUNK_ANCHORS = ((-0.095, -0.12, 0.32), (-0.095, 0.12, 0.32), (-0.095, 0.0, 0.08))
CUFF_ANCHOR = (0.085, 0.0, -0.2)


def _virtual_work(robot, q, link, local, force, moment):
    return generalized_force(robot, q, [(link, local, force)], [(link, moment)])


@pytest.fixture(scope="module")
def posture(jvrc):
    return scrambled_posture(jvrc, 11)


def test_every_column_is_the_virtual_work_of_its_unknown(jvrc, posture):
    model, data = jvrc.pinocchio, jvrc.create_data()
    rng = np.random.default_rng(3)
    cuff_local = np.array(CUFF_ANCHOR)
    cuff_point = world_point(jvrc, data, posture, "R_HIP_Y_S", cuff_local)
    cuff_force = rng.normal(0.0, 80.0, 3)
    normal = rng.normal(size=3)
    trunk_point = world_point(jvrc, data, posture, "WAIST_R_S", np.mean(TRUNK_ANCHORS, axis=0))
    contacts = [
        ContactUnknowns("frame", "WAIST_R_S", trunk_point, rng.normal(size=3), moment=True),
        ContactUnknowns("cuff", "R_HIP_Y_S", cuff_point, cuff_force, surface_normal=normal),
    ]
    jacobian, labels = observation_jacobian(jvrc, data, posture, contacts)
    assert jacobian.shape == (model.nv, 11)
    assert labels[:6] == ["frame Fx", "frame Fy", "frame Fz", "frame Mx", "frame My", "frame Mz"]
    assert labels[6:] == ["cuff Fx", "cuff Fy", "cuff Fz", "cuff s1", "cuff s2"]
    trunk_local = np.mean(TRUNK_ANCHORS, axis=0)
    zero = np.zeros(3)
    for axis in range(3):
        unit = np.eye(3)[axis]
        np.testing.assert_allclose(
            jacobian[:, axis],
            _virtual_work(jvrc, posture, "WAIST_R_S", trunk_local, unit, zero),
            atol=1e-7,
        )
        np.testing.assert_allclose(
            jacobian[:, 3 + axis],
            _virtual_work(jvrc, posture, "WAIST_R_S", trunk_local, zero, unit),
            atol=1e-7,
        )
        np.testing.assert_allclose(
            jacobian[:, 6 + axis],
            _virtual_work(jvrc, posture, "R_HIP_Y_S", cuff_local, unit, zero),
            atol=1e-7,
        )
    # Sliding the cuff's point along each tangent: the residual's change per POINT_SCALE_M.
    placement = data.oMf[jvrc.frame_id("R_HIP_Y_S")]
    slide = 1e-4
    for k, tangent in enumerate(tangent_basis(normal / np.linalg.norm(normal))):
        ahead = placement.actInv(cuff_point + slide * tangent)
        behind = placement.actInv(cuff_point - slide * tangent)
        change = _virtual_work(jvrc, posture, "R_HIP_Y_S", ahead, cuff_force, zero)
        change -= _virtual_work(jvrc, posture, "R_HIP_Y_S", behind, cuff_force, zero)
        np.testing.assert_allclose(
            jacobian[:, 9 + k], change / (2 * slide) * POINT_SCALE_M, atol=1e-6
        )


def test_two_forces_on_one_link_hide_their_squeeze_along_the_line_between_them(jvrc, posture):
    data = jvrc.create_data()
    first = world_point(jvrc, data, posture, "PELVIS_S", (0.1, 0.05, 0.0))
    second = world_point(jvrc, data, posture, "PELVIS_S", (-0.1, -0.05, 0.1))
    contacts = [
        ContactUnknowns("a", "PELVIS_S", first, np.zeros(3)),
        ContactUnknowns("b", "PELVIS_S", second, np.zeros(3)),
    ]
    seen = contact_observability(jvrc, data, posture, contacts)
    # The pelvis is the root: only the base's six rows feel it; a rigid link's wrench is 6
    # numbers, and equal and opposite forces along the line through both points make none.
    assert seen.loaded_rows == 6
    assert seen.rank == 5 and not seen.observable
    along = (second - first) / np.linalg.norm(second - first)
    expected = np.concatenate([along, -along]) / np.sqrt(2.0)
    (direction,) = seen.null_directions
    assert abs(abs(direction @ expected) - 1.0) < 1e-9
    assert seen.singular_values.shape == (6,) and seen.singular_values[-1] < 1e-9


def test_the_lumbar_device_is_seen_declared_and_blind_in_height_with_its_points_searched(jvrc):
    q = _bent(jvrc).initial_q
    data = jvrc.create_data()
    trunk_point = world_point(jvrc, data, q, "WAIST_R_S", np.mean(TRUNK_ANCHORS, axis=0))
    declared = [ContactUnknowns("frame", "WAIST_R_S", trunk_point, np.zeros(3), moment=True)]
    searched = list(declared)
    for side in ("R", "L"):
        link = f"{side}_HIP_Y_S"
        point = world_point(jvrc, data, q, link, CUFF_ANCHOR)
        # A cuff pushes the front of its thigh backwards: along minus the thigh's x axis.
        inward = -data.oMf[jvrc.frame_id(link)].rotation[:, 0]
        declared.append(ContactUnknowns(side, link, point, 130.0 * inward))
        searched.append(ContactUnknowns(side, link, point, 130.0 * inward, False, -inward))
    weights = np.concatenate([np.full(3, 1.0), np.full(3, 1 / 0.3), np.full(jvrc.n_joints, 4.0)])
    seen = contact_observability(jvrc, data, q, declared, weights)
    # The base's 6 rows, the waist's 3 and each hip's 3: 15, against 6 + 3 + 3 unknowns.
    assert seen.loaded_rows == 15
    assert seen.rank == 12 and seen.observable and seen.unobservable() == []
    blind = contact_observability(jvrc, data, q, searched, weights)
    assert blind.loaded_rows == 15 and len(blind.unknowns) == 16
    assert blind.rank == 15 and not blind.observable
    (said,) = blind.unobservable(share=0.3)
    # A vertical force moved between the trunk and the thighs, both thighs alike.
    assert set(said) == {"frame Fz", "R Fz", "L Fz"}
    assert said["frame Fz"] > 0 > said["R Fz"]
    assert said["R Fz"] == pytest.approx(said["L Fz"], abs=0.02)
    summary = blind.as_json()
    assert summary["rank"] == 15 and summary["smallest_singular_value"] == 0.0


@pytest.mark.parametrize(
    ("contact", "weights", "said"),
    [
        (ContactUnknowns("p", "PELVIS_S", np.array([0.0, np.nan, 0.0]), np.zeros(3)), None, "p"),
        (ContactUnknowns("p", "PELVIS_S", np.zeros(3), np.zeros(2)), None, "force"),
        (
            ContactUnknowns("p", "PELVIS_S", np.zeros(3), np.zeros(3), False, np.zeros(3)),
            None,
            "zero",
        ),
        (ContactUnknowns("p", "PELVIS_S", np.zeros(3), np.zeros(3)), np.ones(5), "weights"),
    ],
)
def test_bad_hypotheses_are_refused_with_the_reason(jvrc, posture, contact, weights, said):
    with pytest.raises(InvalidParameterError, match=said):
        contact_observability(jvrc, jvrc.create_data(), posture, [contact], weights)
