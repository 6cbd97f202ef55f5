"""Morphing and motion identified together: the round trip through a stretched JVRC-1."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import RetargetError
from exobench.retarget.identification import identify_morphing
from exobench.retarget.landmarks import JVRC1_LANDMARKS
from exobench.retarget.segments import JVRC1_SEGMENTS
from tests.retarget.helpers import TRUE_SCALES, known_motion, observed_joints, stretched_markers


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
