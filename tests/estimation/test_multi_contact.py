"""Several contacts at once, against analytic truth: the generalized force of known forces at
known surface points (``Σ J_pᵀ F`` at the standing posture) is what `MultiContactTracker` must
take apart again; the point Jacobian it builds on is checked by finite differences."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.estimation.contact.multi_contact import (
    MultiContactConfig,
    MultiContactTracker,
    candidate_links,
    contact_limbs,
)
from exobench.estimation.contact.surface_samples import (
    LinkSurfaceSamples,
    SurfaceHypothesis,
    friction_cone_generators,
    joint_jacobians,
)
from exobench.robot.standing_posture import solve_standing_posture


@pytest.fixture(scope="module")
def meshes(jvrc):
    return LinkMeshes(jvrc)


@pytest.fixture(scope="module")
def links(jvrc, meshes):
    return candidate_links(jvrc, meshes)


@pytest.fixture(scope="module")
def standing(jvrc):
    return solve_standing_posture(jvrc).q


def _push(jvrc, meshes, link, outward, strength, tilt=0.2):
    """A push into ``link``'s surface: its joint, its point and force (joint axes)."""
    joint = int(jvrc.pinocchio.frames[jvrc.frame_id(link)].parentJoint)
    mesh = meshes.joint_mesh(joint)
    direction = np.asarray(outward, dtype=float) / np.linalg.norm(outward)
    hits, _, faces = mesh.ray.intersects_location([mesh.centroid], [direction])
    k = int(np.argmax((hits - mesh.centroid) @ direction))
    normal = mesh.face_normals[faces[k]]
    side = np.cross(normal, [0.0, 0.0, 1.0] if abs(normal[2]) < 0.9 else [1.0, 0.0, 0.0])
    force = strength * (-normal + tilt * side / np.linalg.norm(side))
    return joint, hits[k], force * strength / np.linalg.norm(force)


def _generalized(jvrc, q, pushes):
    """``Σ J_pᵀ F`` of pushes given in their joints' frames."""
    data = jvrc.create_data()
    jacobians = joint_jacobians(jvrc, data, q, [j for j, _, _ in pushes])
    tau = np.zeros(jvrc.pinocchio.nv)
    for joint, point, force in pushes:
        h = SurfaceHypothesis.at(joint, point, np.array([0.0, 0.0, 1.0]), 1.0, "push")
        tau += (h.selector @ jacobians[joint]).T @ force
    return tau, data


def test_the_point_jacobian_moves_the_point_as_finite_differences_do(jvrc, standing):
    model = jvrc.pinocchio
    joint = int(model.frames[jvrc.frame_id("L_ELBOW_P_S")].parentJoint)
    point = np.array([0.01, 0.04, -0.1])
    h = SurfaceHypothesis.at(joint, point, np.array([0.0, 1.0, 0.0]), 1.0, "push")
    data = jvrc.create_data()
    jacobian = h.selector @ joint_jacobians(jvrc, data, standing, [joint])[joint]
    rng = np.random.default_rng(0)
    v = rng.normal(size=model.nv)
    eps = 1e-7

    def world(q):
        pin.forwardKinematics(model, data, q)
        return data.oMi[joint].act(point)

    pin.forwardKinematics(model, data, standing)
    rotation = data.oMi[joint].rotation.copy()
    moved = (world(pin.integrate(model, standing, eps * v)) - world(standing)) / eps
    # The Jacobian gives the point's velocity in its joint's axes.
    assert np.allclose(rotation @ (jacobian @ v), moved, atol=1e-5)


def test_friction_cone_edges_lie_on_the_cone_about_the_inward_normal():
    normal = np.array([0.0, 0.6, 0.8])
    edges = friction_cone_generators(normal, np.tan(np.radians(30.0)), 4, "push")
    assert np.allclose(np.linalg.norm(edges, axis=1), 1.0)
    assert np.allclose(edges @ -normal, np.cos(np.radians(30.0)))
    pulls = friction_cone_generators(normal, np.tan(np.radians(30.0)), 4, "pull")
    assert np.allclose(pulls @ normal, np.cos(np.radians(30.0)))


def test_a_sample_of_the_pushed_link_explains_its_push_and_the_line_finds_its_sample(
    jvrc, meshes, standing
):
    joint, point, force = _push(jvrc, meshes, "R_KNEE_S", [1.0, 0.0, 0.0], 20.0)
    samples = LinkSurfaceSamples(jvrc, meshes, ["R_KNEE_S"], 300)
    nearest = int(np.argmin(np.linalg.norm(samples.points[joint] - point, axis=1)))
    on_sample = samples.points[joint][nearest]
    tau, data = _generalized(jvrc, standing, [(joint, on_sample, force)])
    jacobian = joint_jacobians(jvrc, data, standing, [joint])[joint]
    found = samples.screen(joint, jacobian, tau, 1.0, "push", 0.0)
    assert found is not None
    assert found.cost < 1e-8 * float(tau @ tau)
    assert np.allclose(found.hypothesis.point, on_sample)
    # A pull along the same force leaves from the other side: no sample pulls it in its cone.
    assert samples.screen(joint, jacobian, tau, 0.2, "pull", 0.0) is None
    k = samples.nearest_on_line(joint, on_sample, force / np.linalg.norm(force), "push", 0.02)
    assert k is not None
    assert np.linalg.norm(samples.points[joint][k] - on_sample) < 0.02


@pytest.mark.parametrize(
    "pushes",
    [
        [("R_KNEE_S", [1.0, 0.0, 0.0], 20.0)],
        [("L_ELBOW_Y_S", [0.0, 1.0, 0.0], 15.0), ("R_HIP_Y_S", [1.0, 0.0, 0.0], 25.0)],
        [
            ("L_ELBOW_Y_S", [0.0, 1.0, 0.0], 15.0),
            ("R_KNEE_S", [1.0, 0.0, 0.0], 30.0),
            ("R_SHOULDER_Y_S", [0.0, -1.0, 0.0], 20.0),
        ],
    ],
    ids=["one", "two", "three"],
)
def test_the_tracker_takes_apart_up_to_three_pushes_on_different_limbs(
    jvrc, meshes, links, standing, pushes
):
    truth = [_push(jvrc, meshes, link, outward, strength) for link, outward, strength in pushes]
    tau, data = _generalized(jvrc, standing, truth)
    tracker = MultiContactTracker(jvrc, meshes, links, np.full(jvrc.n_joints, 0.15), "push")
    # 0.2 s of a held contact at 200 Hz: a search every 50 ms, tracked in between.
    for k in range(40):
        found = tracker.step(0.005 * k, standing, tau)
    assert len(found) == len(truth)
    pin.forwardKinematics(jvrc.pinocchio, data, standing)
    for (joint, point, force), (link, _, _) in zip(truth, pushes, strict=True):
        where = data.oMi[joint].act(point)
        contact = min(found, key=lambda c: np.linalg.norm(c.point_m - where))
        assert contact.link == link
        # Measured: within 0.1 mm and 0.01 N for one and two; with three, the elbow's point
        # 12 mm and 0.4 N off (the other contacts' small errors move its line of action).
        assert np.linalg.norm(contact.point_m - where) < (0.01 if len(truth) < 3 else 0.02)
        assert np.linalg.norm(contact.force_N - data.oMi[joint].rotation @ force) < 1.0


def test_two_pushes_no_limb_sees_are_two_torso_contacts(jvrc, meshes, links, standing):
    """A push on the front of the trunk and one on the back of the pelvis load only the base's
    and the waist's rows: no limb carries either, and one torso contact cannot explain both
    (before the second torso slot, one was found, 10–25 N off). Two contacts there have one
    unknown more (two forces, two points on surfaces: 10) than the rows they load (the base's
    six and the waist's three): they are found on their links, their sum exactly, each within
    a few centimetres and newtons."""
    pushes = [("WAIST_R_S", [1.0, 0.0, 0.0], 20.0), ("PELVIS_S", [-1.0, 0.0, 0.0], 15.0)]
    truth = [_push(jvrc, meshes, link, outward, strength) for link, outward, strength in pushes]
    tau, data = _generalized(jvrc, standing, truth)
    thresholds = np.full(jvrc.n_joints, 0.15)
    limbs = [jvrc.joint_index(n) for n in jvrc.joint_names if not n.startswith("WAIST")]
    assert np.all(np.abs(tau[6:][limbs]) < thresholds[limbs])
    tracker = MultiContactTracker(jvrc, meshes, links, thresholds, "push")
    for k in range(40):
        found = tracker.step(0.005 * k, standing, tau)
    assert len(found) == 2 and {c.limb for c in found} == {"waist"}
    pin.forwardKinematics(jvrc.pinocchio, data, standing)
    total = np.zeros(3)
    for (joint, point, force), (link, _, _) in zip(truth, pushes, strict=True):
        where = data.oMi[joint].act(point)
        contact = min(found, key=lambda c: np.linalg.norm(c.point_m - where))
        assert contact.link == link
        # Measured: 30 mm and 3.0 N off each.
        assert np.linalg.norm(contact.point_m - where) < 0.04
        assert np.linalg.norm(contact.force_N - data.oMi[joint].rotation @ force) < 4.0
        total += data.oMi[joint].rotation @ force
    np.testing.assert_allclose(sum(c.force_N for c in found), total, atol=0.1)


def test_no_residual_gives_no_contact_and_reset_forgets(jvrc, meshes, links, standing):
    tracker = MultiContactTracker(jvrc, meshes, links, np.full(jvrc.n_joints, 0.15))
    assert tracker.step(0.0, standing, np.zeros(jvrc.pinocchio.nv)) == ()
    truth = [_push(jvrc, meshes, "R_KNEE_S", [1.0, 0.0, 0.0], 20.0)]
    tau, _ = _generalized(jvrc, standing, truth)
    assert len(tracker.step(0.005, standing, tau)) == 1
    tracker.reset()
    assert tracker.step(0.01, standing, np.zeros(jvrc.pinocchio.nv)) == ()


def test_the_candidates_leave_out_soles_and_fingers_and_limbs_follow_the_groups(jvrc, links):
    soles = {sole.link for sole in jvrc.soles.values()}
    assert not soles & set(links)
    assert not any("INDEX" in link or "THUMB" in link or "LITTLE" in link for link in links)
    assert jvrc.description.frames["pelvis"] in links
    model = jvrc.pinocchio
    limbs, torso = contact_limbs(
        jvrc, [int(model.frames[jvrc.frame_id(k)].parentJoint) for k in links]
    )
    assert {"left_arm", "right_arm", "left_leg", "right_leg", "neck"} <= set(limbs)
    assert 1 in torso and int(model.getJointId("WAIST_R")) in torso


def test_the_tracker_refuses_thresholds_of_the_wrong_size(jvrc, meshes, links):
    with pytest.raises(InvalidParameterError, match="thresholds"):
        MultiContactTracker(jvrc, meshes, links, np.ones(3))
    with pytest.raises(InvalidParameterError, match="thresholds"):
        MultiContactTracker(
            jvrc, meshes, links, np.zeros(jvrc.n_joints), config=MultiContactConfig()
        )
