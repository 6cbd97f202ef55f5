"""`JointDrives` and the location average's time constant: what they accept and compute."""

import numpy as np
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_estimator import location_time_constant_s
from exobench.estimation.contact.joint_drives import JointDrives
from exobench.estimation.contact.momentum_observer import GeneralizedMomentumObserver


@pytest.mark.parametrize(
    ("armature", "viscous", "words"),
    [
        ([0.1, 0.1], [0.5], "one armature and one viscous friction per joint"),
        ([0.1, -0.1], [0.5, 0.5], "must not be negative"),
        ([0.1, np.nan], [0.5, 0.5], "must be finite"),
    ],
    ids=["shapes", "negative", "nan"],
)
def test_bad_joint_drives_are_refused(armature, viscous, words):
    with pytest.raises(InvalidParameterError, match=words):
        JointDrives(np.array(armature), np.array(viscous))


def test_drives_for_another_robot_are_refused(jvrc):
    with pytest.raises(InvalidParameterError, match="joint drives for 3 joints"):
        GeneralizedMomentumObserver(jvrc, 150.0, JointDrives.none(3))


def test_the_location_average_shortens_with_the_joints_speed():
    assert location_time_constant_s(0.1, 0.01, 0.0) == 0.1
    # 0.5 rad/s: 0.1 / (1 + 0.1 * 0.5 / 0.01) = 1/60 s; the joint turns 8 mrad in it.
    assert location_time_constant_s(0.1, 0.01, 0.5) == pytest.approx(0.1 / 6.0)
    assert location_time_constant_s(0.1, 0.01, -0.5) == pytest.approx(0.1 / 6.0)
    assert location_time_constant_s(0.1, 0.0, 5.0) == 0.1
