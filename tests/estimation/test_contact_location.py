"""Which link is touched, along which line and where, against the simulator's truth (a standing
JVRC-1 pulled and pushed by a probe) and against an analytic case."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_link import ContactLinkSearch, calibrate_joint_thresholds
from exobench.estimation.contact.contact_point import (
    LinkMeshes,
    locate_contact_point,
    pick_crossing,
)
from exobench.estimation.contact.line_of_action import compute_line_of_action
from exobench.robot.standing_posture import solve_standing_posture
from tests.estimation.contact_scenarios import ELBOW_PULL, estimate, pull, run_contact_scenario


@pytest.fixture(scope="module")
def meshes(jvrc):
    return LinkMeshes(jvrc)


def _surface_point(jvrc, meshes, link, outward_in_joint):
    """A point on ``link``'s mesh (link frame) and its outward normal (world, standing)."""
    model = jvrc.pinocchio
    frame = model.frames[jvrc.frame_id(link)]
    mesh = meshes.joint_mesh(int(frame.parentJoint))
    direction = np.asarray(outward_in_joint, dtype=float)
    direction /= np.linalg.norm(direction)
    hits, _, triangles = mesh.ray.intersects_location([mesh.centroid], [direction])
    k = int(np.argmax((hits - mesh.centroid) @ direction))
    data = jvrc.create_data()
    pin.forwardKinematics(model, data, solve_standing_posture(jvrc).q)
    normal = data.oMi[frame.parentJoint].rotation @ mesh.face_normals[triangles[k]]
    return tuple(frame.placement.actInv(hits[k])), tuple(normal)


def _estimate(run):
    """Residuals and base forces along the run; thresholds from its contact-free start."""
    rows = [(e.time_s, e.q, e.residual, e.force_N) for e in estimate(run)]
    free = np.array([r[6:] for t, _, r, _ in rows if 0.1 < t < 0.75])
    # The estimator's world is set between the soles; the simulator's is elsewhere.
    offset = run.run.truth[0, 1:4] - rows[0][1][:3]
    return rows, calibrate_joint_thresholds(free), offset


def _located(run, meshes, kind):
    rows, thresholds, offset = _estimate(run)
    search = ContactLinkSearch(run.robot, thresholds)
    data = run.robot.create_data()
    found = []
    for time_s, q, residual, force in rows:
        if 1.0 < time_s < 1.8:
            links = search.find(residual[6:])
            assert len(links) == 1, (time_s, links)
            line = compute_line_of_action(run.robot, data, q, residual, force, links[0])
            # The lines' pass placed the bodies at q: the point is the same without placing
            # them again.
            point = locate_contact_point(meshes, data, q, line, kind, kinematics=False)
            again = locate_contact_point(meshes, run.robot.create_data(), q, line, kind)
            assert (point is None) == (again is None)
            if point is not None and again is not None:
                assert point.link == again.link
                np.testing.assert_array_equal(point.point_m, again.point_m)
            truth = run.truth_at(time_s, ["probe_px_m", "probe_py_m", "probe_pz_m"]) - offset
            found.append((links[0], line.distance_to(truth), point, truth))
    return found


def test_a_pull_off_the_elbow_axis_is_found_on_the_elbow_link(jvrc, meshes):
    for link, distance, _, _ in _located(run_contact_scenario((ELBOW_PULL,), 2.2), meshes, "pull"):
        assert link == "L_ELBOW_P_S"
        assert distance < 0.005


def test_a_pull_along_the_elbow_axis_is_placed_on_the_elbow_through_the_subtree(jvrc, meshes):
    """The force parallel to the elbow's axis gives it no torque: the search finds the joint
    above (the thesis's blame on the shoulder); the line then misses the shoulder's mesh and
    meets the elbow's."""
    point, normal = _surface_point(jvrc, meshes, "L_ELBOW_P_S", (0.2, 1.0, 0.0))
    probe = pull("probe", "L_ELBOW_P_S", 25.0, 0.8, 1.8, point_in_link_m=point, direction=normal)
    for link, distance, located, truth in _located(
        run_contact_scenario((probe,), 2.2), meshes, "pull"
    ):
        assert link == "L_SHOULDER_Y_S"
        assert distance < 0.005
        assert located is not None and located.on_subtree and located.link == "L_ELBOW_P_S"
        assert np.linalg.norm(located.point_m - truth) < 0.005


def test_a_push_on_the_back_of_the_trunk_is_placed_where_it_enters(jvrc, meshes):
    """A push along the waist roll's axis gives that joint no torque: the search finds the
    waist pitch's link, and the line meets the trunk's surface in its subtree."""
    point, normal = _surface_point(jvrc, meshes, "WAIST_R_S", (-1.0, 0.0, 0.3))
    inwards = tuple(-np.asarray(normal))
    probe = pull("probe", "WAIST_R_S", 20.0, 0.8, 1.8, point_in_link_m=point, direction=inwards)
    for link, distance, located, truth in _located(
        run_contact_scenario((probe,), 2.2), meshes, "push"
    ):
        assert link in ("WAIST_R_S", "WAIST_P_S")
        # Measured 6 mm on average, 11 mm at worst (the sway right after the push).
        assert distance < 0.015
        assert located is not None and located.link == "WAIST_R_S"
        assert np.linalg.norm(located.point_m - truth) < 0.015


def _forearm_force(jvrc, seed, force):
    """A bent posture, a point on the right forearm and a force there: its generalized force.

    Returns:
        The configuration, the point (world), the force's moment about the link's origin and
        the generalized force ``J_tᵀF + J_rᵀn`` (all rows).
    """
    model, data = jvrc.pinocchio, jvrc.create_data()
    rng = np.random.default_rng(seed)
    q = solve_standing_posture(jvrc).q.copy()
    q[7:] += rng.normal(0.0, 0.1, model.nq - 7)
    frame = jvrc.frame_id("R_ELBOW_P_S")
    pin.framesForwardKinematics(model, data, q)
    placement = data.oMf[frame]
    point = placement.act(np.array([0.02, -0.03, -0.12]))
    jacobian = pin.computeFrameJacobian(
        model, data, q, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    moment = np.cross(point - placement.translation, force)
    return q, point, moment, jacobian.T @ np.concatenate([force, moment])


def test_the_line_of_action_of_an_exact_force_passes_through_its_point(jvrc):
    """Analytic: the generalized force of a known force at a known point on the forearm."""
    data = jvrc.create_data()
    force = np.array([5.0, -12.0, 7.0])
    q, point, moment, residual = _forearm_force(jvrc, 0, force)
    line = compute_line_of_action(jvrc, data, q, residual, force, "R_ELBOW_P_S")
    assert line.distance_to(point) < 1e-9
    np.testing.assert_allclose(line.moment_Nm, moment, atol=1e-9)
    np.testing.assert_allclose(line.direction, force / np.linalg.norm(force), atol=1e-12)
    with pytest.raises(InvalidParameterError):
        compute_line_of_action(jvrc, data, q, residual, np.zeros(3), "R_ELBOW_P_S")


def test_the_search_takes_the_most_distal_joint_over_its_threshold(jvrc):
    search = ContactLinkSearch(jvrc, np.full(jvrc.n_joints, 0.5))
    torques = np.zeros(jvrc.n_joints)
    assert search.find(torques) == ()
    for name in ("WAIST_Y", "L_SHOULDER_P", "L_SHOULDER_R", "L_ELBOW_P"):
        torques[jvrc.joint_index(name)] = 2.0
    assert search.find(torques) == ("L_ELBOW_P_S",)
    # A second contact on the other arm's branch is a second link.
    torques[jvrc.joint_index("R_SHOULDER_P")] = 2.0
    assert search.find(torques) == ("L_ELBOW_P_S", "R_SHOULDER_P_S")
    with pytest.raises(InvalidParameterError):
        ContactLinkSearch(jvrc, np.zeros(jvrc.n_joints))


def test_thresholds_come_from_each_joints_own_residual():
    residuals = np.array([[0.01, -0.5, 0.0], [0.02, 0.4, 0.0]])
    thresholds = calibrate_joint_thresholds(residuals, margin=2.0, floor_Nm=0.1)
    np.testing.assert_allclose(thresholds, [0.1, 1.0, 0.1])
    # A joint's friction holds torque without showing in a quiet stance: it raises the floor.
    with_friction = calibrate_joint_thresholds(
        residuals, margin=2.0, floor_Nm=0.1, friction_Nm=np.array([1.0, 0.2, 0.0])
    )
    np.testing.assert_allclose(with_friction, [1.1, 1.0, 0.1])
    with pytest.raises(InvalidParameterError):
        calibrate_joint_thresholds(residuals, friction_Nm=np.ones(2))
    with pytest.raises(InvalidParameterError):
        calibrate_joint_thresholds(np.zeros((0, 3)))
    with pytest.raises(InvalidParameterError):
        calibrate_joint_thresholds(np.array([[np.nan, 0.0, 0.0]]))


def test_the_lines_of_several_links_are_each_links_own(jvrc):
    """Analytic: one kinematics pass for all candidates gives each link's own least squares."""
    from exobench.estimation.contact.line_of_action import compute_lines_of_action

    model, data = jvrc.pinocchio, jvrc.create_data()
    force = np.array([-4.0, 9.0, 3.0])
    q, _, _, exact = _forearm_force(jvrc, 1, force)
    residual = exact + np.random.default_rng(2).normal(0.0, 0.05, model.nv)
    links = ["R_ELBOW_P_S", "R_SHOULDER_Y_S", "R_WRIST_Y_S", "WAIST_R_S"]
    lines = compute_lines_of_action(jvrc, data, q, residual, force, links)
    for link, line in zip(links, lines, strict=True):
        j = pin.computeFrameJacobian(
            model, data, q, jvrc.frame_id(link), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        left = residual - j[:3].T @ force
        n = np.linalg.lstsq(j[3:].T, left, rcond=None)[0]
        np.testing.assert_allclose(line.moment_Nm, n, atol=1e-9)
        assert line.unexplained == pytest.approx(np.linalg.norm(left - j[3:].T @ n), abs=1e-9)
    # The touched link explains the residual best; a link beyond it must also explain its
    # joints' zero torques, one above it cannot give the elbow's.
    assert min(lines, key=lambda line: line.unexplained).link == "R_ELBOW_P_S"


@pytest.mark.parametrize(
    ("link", "force_N", "point", "direction"),
    [
        # Two pushes of the lifting sweep (`exobench contact-sweep`, cases 7 and 18), here
        # standing: through the neck yaw's and the left shoulder pitch's axes, the search names
        # the trunk, whose surface the line crosses too, behind the pushed link. (The sweep's
        # earlier draws pushed the wrist yaw's link through the forearm and the hip roll's
        # through the pelvis, which no probe can: the sweep now draws reachable pushes.)
        ("NECK_Y_S", 22.06, (-0.0015, 0.0300, -0.0263), (0.0680, -0.9033, -0.4235)),
        ("L_SHOULDER_P_S", 45.10, (-0.0080, 0.0553, 0.0083), (-0.3198, -0.9393, 0.1242)),
    ],
)
def test_a_push_on_a_link_whose_joint_it_hardly_loads_is_placed_on_that_link(
    jvrc, meshes, link, force_N, point, direction
):
    """The push loads its own link's joint too little: the search names a link above, whose
    surface the line also crosses. The estimator also tries the links below, the one a single
    force explains best first, and takes the first whose own surface the line crosses."""
    from exobench.estimation.contact.contact_estimator import (
        ContactEstimator,
        ContactEstimatorConfig,
    )

    probe = pull(
        "probe",
        link,
        force_N,
        0.8,
        1.8,
        point_in_link_m=point,
        direction=direction,
        direction_in="link",
    )
    run = run_contact_scenario((probe,), 2.2)
    rows, thresholds, offset = _estimate(run)
    search = ContactLinkSearch(jvrc, thresholds)
    estimator = ContactEstimator(jvrc, thresholds, ContactEstimatorConfig(kind="push"), meshes)
    estimator.reset(run.readings[0])
    searched, placed, errors = [], [], []
    for reading, (time_s, _, residual, _) in zip(run.readings[1:], rows, strict=True):
        found = estimator.step(reading)
        if 1.0 < time_s < 1.8:
            searched.append(search.find(residual[6:]) or (search.root_link,))
            placed.append(found.point.link if found.point else None)
            truth = run.truth_at(time_s, ["probe_px_m", "probe_py_m", "probe_pz_m"]) - offset
            if found.point is not None:
                errors.append(np.linalg.norm(found.point.point_m - truth))
    # The depth-first search alone names another link most of the time.
    assert sum(link not in links for links in searched) > 0.5 * len(searched)
    assert placed.count(link) >= 0.95 * len(placed), placed[:10]
    assert np.median(errors) < 0.01


def test_a_line_that_passes_beside_its_link_is_put_on_the_link_s_nearest_surface(jvrc, meshes):
    """A weak push's line, a few degrees off, passes the forearm without crossing it."""
    from exobench.estimation.contact.contact_point import nearest_contact_point
    from exobench.estimation.contact.line_of_action import LineOfAction

    model, data = jvrc.pinocchio, jvrc.create_data()
    q = solve_standing_posture(jvrc).q
    joint = int(model.frames[jvrc.frame_id("R_ELBOW_P_S")].parentJoint)
    mesh = meshes.joint_mesh(joint)
    pin.forwardKinematics(model, data, q)
    placement = data.oMi[joint]
    lo, hi = mesh.bounds
    centre = placement.act((lo + hi) / 2.0)
    direction = placement.rotation @ np.array([1.0, 0.0, 0.0])  # forwards, across the forearm
    side = placement.rotation @ np.array([0.0, 1.0, 0.0])
    for gap_m, expected in ((0.01, True), (0.1, False)):
        # A line along x, beside the mesh's extent in y by ``gap_m``.
        through = centre + (float(hi[1] - lo[1]) / 2.0 + gap_m) * side
        line = LineOfAction("R_ELBOW_P_S", through, direction, 10.0 * direction, np.zeros(3))
        assert locate_contact_point(meshes, data, q, line, "push") is None
        point = nearest_contact_point(meshes, data, q, line, "push")
        assert (point is not None) == expected
        if point is not None:
            assert point.link == "R_ELBOW_P_S" and not point.on_subtree
            assert line.distance_to(point.point_m) < gap_m + 0.01
            assert float(point.normal @ direction) < 0.0  # the side the push enters


def test_a_push_acts_where_its_line_first_enters_and_a_pull_where_it_last_leaves():
    direction = np.array([1.0, 0.0, 0.0])
    # Entering at 0.1 and 0.3 (normals against the line), leaving at 0.2 and 0.4.
    normals = np.array([[-1.0, 0, 0], [1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0]])
    distances = np.array([0.3, 0.4, 0.1, 0.2])
    assert pick_crossing(normals, distances, direction, "push") == 2
    assert pick_crossing(normals, distances, direction, "pull") == 1
    # Through an edge, two triangles at one distance: the first listed for a push, the last
    # for a pull.
    edge = np.array([0.1, 0.1, 0.5, 0.5])
    tilted = np.array([[-1.0, 0.1, 0], [-1.0, -0.1, 0], [1.0, 0.1, 0], [1.0, -0.1, 0]])
    assert pick_crossing(tilted, edge, direction, "push") == 0
    assert pick_crossing(tilted, edge, direction, "pull") == 3
    assert pick_crossing(normals[[1, 3]], distances[[1, 3]], direction, "push") is None
    assert pick_crossing(normals[[0, 2]], distances[[0, 2]], direction, "pull") is None


def test_a_push_is_put_on_the_link_its_line_reaches_first_not_one_behind_it(jvrc, meshes):
    """Analytic: a push down on top of the neck, whose line goes on into the trunk. Where the
    two links explain the residual about alike (the neck's joints blind to it), the trunk's
    crossing lies behind the neck's body, which a probe cannot reach: the neck's is taken."""
    from exobench.estimation.contact.contact_estimator import _unhidden_point
    from exobench.estimation.contact.contact_point import ray_is_blocked
    from exobench.estimation.contact.line_of_action import LineOfAction

    model, data = jvrc.pinocchio, jvrc.create_data()
    q = solve_standing_posture(jvrc).q
    pin.forwardKinematics(model, data, q)
    neck = jvrc.parent_joint(jvrc.frame_id("NECK_Y_S"))
    centre = data.oMi[neck].act(meshes.joint_triangles(neck).centre)
    down = np.array([0.0, 0.0, -1.0])

    def line(link, unexplained):
        return LineOfAction(link, centre, down, 20.0 * down, np.zeros(3), unexplained)

    trunk = locate_contact_point(meshes, data, q, line("WAIST_R_S", 1.0), "push")
    on_neck = locate_contact_point(meshes, data, q, line("NECK_Y_S", 1.0), "push")
    assert trunk is not None and on_neck is not None
    assert on_neck.point_m[2] > trunk.point_m[2] + 0.02  # the neck's top is met first
    trunk_joint = jvrc.parent_joint(jvrc.frame_id("WAIST_R_S"))
    assert ray_is_blocked(meshes, data, [neck], trunk.point_m, -down)
    assert not ray_is_blocked(meshes, data, [trunk_joint], on_neck.point_m, -down)
    # The trunk explains a hair better, but its point is hidden: the neck's is taken.
    lines = [line("WAIST_R_S", 1.0), line("NECK_Y_S", 1.2)]
    chosen = _unhidden_point(meshes, data, q, lines, "push", 0.02, 3.0)
    assert chosen is not None and chosen[1].link == "NECK_Y_S"
    np.testing.assert_allclose(chosen[1].point_m, on_neck.point_m)
    # A link that explains far worse does not take it; a pull leaves where it last leaves.
    assert (
        _unhidden_point(meshes, data, q, [lines[0], line("NECK_Y_S", 5.0)], "push", 0.02, 3.0)
        is None
    )
    pulled = _unhidden_point(meshes, data, q, lines, "pull", 0.02, 3.0)
    assert pulled is not None and pulled[1].link == "WAIST_R_S"
