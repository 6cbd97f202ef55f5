"""The morphed robot's markers: linear in the morphing, Jacobians against finite differences."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import MarkerMapError, RobotModelError
from exobench.retarget.landmarks import RobotLandmark
from exobench.retarget.morphed_model import (
    MarkerPositionTerms,
    MorphedModel,
    Morphing,
    marker_position_terms,
    marker_sites,
    nominal_offsets,
    segment_of_joints,
)
from exobench.retarget.segments import MorphSegment
from tests.retarget.helpers import JVRC1_LANDMARKS, JVRC1_SEGMENTS


def _random_state(model, rng):
    q = pin.randomConfiguration(model)
    q[:3] = rng.uniform(-0.5, 0.5, 3)
    scales = {s.name: float(rng.uniform(0.85, 1.15)) for s in JVRC1_SEGMENTS}
    return q, scales


def test_markers_are_linear_in_scales_and_offsets(jvrc):
    model = jvrc.pinocchio
    rng = np.random.default_rng(3)
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    segment_of = segment_of_joints(model, JVRC1_SEGMENTS)
    for _ in range(5):
        q, scales = _random_state(model, rng)
        offsets = {s.name: rng.uniform(-0.2, 0.2, 3) for s in sites}
        morphed = MorphedModel(model, JVRC1_SEGMENTS, sites, Morphing(scales, offsets))
        fixed, stretch, rotation = marker_position_terms(
            model, model.createData(), q, sites, segment_of, len(JVRC1_SEGMENTS)
        )
        s = np.array([scales[seg.name] for seg in JVRC1_SEGMENTS])
        linear = np.array(
            [
                fixed[m] + stretch[m] @ s + rotation[m] @ site.offset_in_joint(offsets[site.name])
                for m, site in enumerate(sites)
            ]
        )
        np.testing.assert_allclose(linear, morphed.marker_positions(q), atol=1e-12)


def test_vectorized_terms_equal_the_joint_by_joint_ones(jvrc):
    model = jvrc.pinocchio
    rng = np.random.default_rng(7)
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    segment_of = segment_of_joints(model, JVRC1_SEGMENTS)
    terms = MarkerPositionTerms(model, sites, JVRC1_SEGMENTS)
    for _ in range(3):
        q, _ = _random_state(model, rng)
        plain = marker_position_terms(
            model, model.createData(), q, sites, segment_of, len(JVRC1_SEGMENTS)
        )
        for fast, slow in zip(terms(q), plain, strict=True):
            np.testing.assert_allclose(fast, slow, atol=1e-13)


def test_marker_jacobian_matches_finite_differences(jvrc):
    model = jvrc.pinocchio
    rng = np.random.default_rng(4)
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    q, scales = _random_state(model, rng)
    morphing = Morphing(scales, nominal_offsets(sites, JVRC1_LANDMARKS, JVRC1_SEGMENTS, scales))
    morphed = MorphedModel(model, JVRC1_SEGMENTS, sites, morphing)
    pin.computeJointJacobians(morphed.model, morphed.data, q)
    pin.updateFramePlacements(morphed.model, morphed.data)
    eps = 1e-7
    base = morphed.marker_positions(q)
    numeric = np.zeros((len(sites), 3, model.nv))
    for k in range(model.nv):
        step = np.zeros(model.nv)
        step[k] = eps
        numeric[:, :, k] = (morphed.marker_positions(pin.integrate(model, q, step)) - base) / eps
    pin.computeJointJacobians(morphed.model, morphed.data, q)
    pin.updateFramePlacements(morphed.model, morphed.data)
    for m, frame in enumerate(morphed.marker_frames):
        analytic = pin.getFrameJacobian(
            morphed.model, morphed.data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )[:3]
        np.testing.assert_allclose(analytic, numeric[m], atol=2e-6)
    # The whole-array form (every marker from data.J at once) against both.
    positions, jacobians = morphed.marker_jacobians(q)
    np.testing.assert_allclose(positions, base, atol=1e-12)
    np.testing.assert_allclose(jacobians, numeric, atol=2e-6)
    for m, frame in enumerate(morphed.marker_frames):
        np.testing.assert_allclose(positions[m], morphed.data.oMf[frame].translation, atol=1e-12)


def test_the_terms_from_the_morphed_placements_are_those_of_the_plain_model(jvrc):
    """A morphing turns nothing: the stretched model's placements give the same terms."""
    model = jvrc.pinocchio
    rng = np.random.default_rng(6)
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    terms = MarkerPositionTerms(model, sites, JVRC1_SEGMENTS)
    for _ in range(3):
        q, scales = _random_state(model, rng)
        offsets = nominal_offsets(sites, JVRC1_LANDMARKS, JVRC1_SEGMENTS, scales)
        morphed = MorphedModel(model, JVRC1_SEGMENTS, sites, Morphing(scales, offsets))
        morphed.marker_jacobians(q)
        placed = terms.from_placements(morphed.joint_placements())
        for fast, plain in zip(placed, terms(q), strict=True):
            np.testing.assert_allclose(fast, plain, atol=1e-13)


def test_stretching_a_segment_lengthens_it_and_turns_nothing(jvrc):
    model = jvrc.pinocchio
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    ones = {s.name: 1.0 for s in JVRC1_SEGMENTS}
    longer = ones | {"thigh": 1.1}
    q = pin.neutral(model)
    plain = MorphedModel(
        model, JVRC1_SEGMENTS, sites, Morphing(ones, {s.name: np.zeros(3) for s in sites})
    )
    stretched = MorphedModel(
        model, JVRC1_SEGMENTS, sites, Morphing(longer, {s.name: np.zeros(3) for s in sites})
    )
    for morphed in (plain, stretched):
        pin.forwardKinematics(morphed.model, morphed.data, q)
    hip, knee = model.getJointId("R_HIP_Y"), model.getJointId("R_KNEE")
    length = [
        np.linalg.norm(m.data.oMi[knee].translation - m.data.oMi[hip].translation)
        for m in (plain, stretched)
    ]
    assert length[1] == pytest.approx(1.1 * length[0])
    np.testing.assert_allclose(plain.data.oMi[knee].rotation, stretched.data.oMi[knee].rotation)
    # A marker rides on its link's scale: the knee marker sits 10 % lower on the longer thigh.
    offsets = nominal_offsets(sites, JVRC1_LANDMARKS, JVRC1_SEGMENTS, longer)
    assert offsets["RKNE"][2] == pytest.approx(1.1 * JVRC1_LANDMARKS["RKNE"].offset_m[2])
    assert offsets["RHEE"][2] == pytest.approx(JVRC1_LANDMARKS["RHEE"].offset_m[2])


def test_unknown_links_and_joints_are_named(jvrc):
    model = jvrc.pinocchio
    with pytest.raises(MarkerMapError, match=r"'XSHIN'.*no link 'SHIN'"):
        marker_sites(model, {"XSHIN": RobotLandmark("SHIN", (0.0, 0.0, 0.0))}, JVRC1_SEGMENTS)
    with pytest.raises(RobotModelError, match="unknown joint 'KNEE'"):
        segment_of_joints(model, (MorphSegment("thigh", ("KNEE",)),))
