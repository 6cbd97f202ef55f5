"""The lumbar device's fit from a robot's body dimensions (`fit_lumbar_device`)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exobench.robot.bundled_robots import robot_description
from exobench.robot.fit_lumbar_device import (
    REFERENCE_MUSCLE_DIAMETER_M,
    REFERENCE_UPPER_BODY_MOMENT_NM,
    fit_lumbar_device,
    lumbar_device_fit,
    upper_body_moment_Nm,
)
from exobench.robot.model import load_robot_model
from tests.robot.test_bundled_robots import ROBOTS, _needs_provider

POINTS = (
    "hinge_in_trunk_m",
    "shoulder_anchor_in_trunk_m",
    "back_pad_anchor_in_trunk_m",
    "cuff_anchor_in_thigh_m",
    "frame_center_in_trunk_m",
)


def test_the_reference_torque_is_jvrc1s(jvrc):
    assert upper_body_moment_Nm(jvrc) == pytest.approx(REFERENCE_UPPER_BODY_MOMENT_NM, abs=0.05)


def test_the_fit_lands_within_a_centimetre_of_jvrc1s_hand_fit(jvrc):
    given = jvrc.description.lumbar_device
    assert given is not None
    fitted = fit_lumbar_device(jvrc)
    for name in POINTS:
        gap = np.subtract(getattr(fitted, name), getattr(given, name))
        assert np.linalg.norm(gap) < 0.01, name
    # Sized on JVRC-1 itself, the muscles are the reference ones.
    assert fitted.muscle_diameter_m == pytest.approx(REFERENCE_MUSCLE_DIAMETER_M, rel=1e-3)
    assert lumbar_device_fit(jvrc) is given


def test_the_fit_ignores_the_loads_the_robot_carries(jvrc_loaded, jvrc):
    assert fit_lumbar_device(jvrc_loaded) == fit_lumbar_device(jvrc)


@pytest.mark.parametrize("name", ROBOTS)
def test_each_robot_gets_a_fit_on_its_body(name):
    _needs_provider(name)
    robot = load_robot_model(robot_description(name))
    fit = fit_lumbar_device(robot)
    hinge = np.array(fit.hinge_in_trunk_m)
    hip = robot.pinocchio.getJointId(robot.description.legs["left"].hip)
    # Beside the hip, outside the body; the straps behind the trunk's frame origin.
    data = robot.create_data()

    pin.framesForwardKinematics(
        robot.pinocchio, data, robot.configuration(np.zeros(robot.n_joints))
    )
    trunk = data.oMf[robot.frame_id(robot.frame_name("trunk"))]
    hip_in_trunk = trunk.actInv(data.oMi[hip]).translation
    assert hinge[2] == pytest.approx(hip_in_trunk[2])
    assert hinge[1] > hip_in_trunk[1] + 0.04
    assert fit.back_pad_anchor_in_trunk_m[0] < 0.0
    assert fit.shoulder_anchor_in_trunk_m[2] > fit.back_pad_anchor_in_trunk_m[2] > hinge[2]
    # The muscles grow with the square root of what the hinges hold up.
    ratio = upper_body_moment_Nm(robot) / REFERENCE_UPPER_BODY_MOMENT_NM
    assert fit.muscle_diameter_m == pytest.approx(REFERENCE_MUSCLE_DIAMETER_M * np.sqrt(ratio))
