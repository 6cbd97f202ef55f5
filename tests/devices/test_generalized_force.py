"""The devices' ground-truth generalized force, recomputed independently with Pinocchio."""

import copy

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from exobench.devices.config import IdealTorqueConfig, PneumaticLumbarConfig, TorquePoint
from exobench.devices.schedule import parse_schedule
from exobench.robot.dynamics import frame_jacobian
from tests.devices.helpers import pinocchio_configuration, plant_with_device
from tests.sim.helpers import hold


def _world_rotation(robot, data, q, frame):
    pin.framesForwardKinematics(robot.pinocchio, data, q)
    return data.oMf[robot.frame_id(frame)].rotation


def test_ideal_couple_is_exactly_the_jacobian_mapping():
    config = IdealTorqueConfig(
        profile=(TorquePoint(time_s=0.0, torque_Nm=0.0), TorquePoint(time_s=0.5, torque_Nm=35.0))
    )
    plant, device, command = plant_with_device(config)
    hold(plant, command, 0.8)
    # Evaluate the device at the current state on a copy of the data.
    data = copy.copy(plant.data)
    mujoco.mj_forward(plant.model, data)
    device.step(data, plant.model.opt.timestep)
    robot = device.robot
    q = pinocchio_configuration(plant)
    pdata = robot.create_data()
    lateral = _world_rotation(robot, pdata, q, "trunk")[:, 1]
    tau = device.torque_at(float(data.time))
    assert tau == pytest.approx(35.0)
    expected = frame_jacobian(robot, pdata, q, "trunk")[3:].T @ (-tau * lateral)
    for thigh in ("right_thigh", "left_thigh"):
        expected += frame_jacobian(robot, pdata, q, thigh)[3:].T @ (0.5 * tau * lateral)
    np.testing.assert_allclose(device.robot_force, expected, atol=1e-9 * tau)
    np.testing.assert_allclose(device.actuator_force, expected, atol=1e-9 * tau)
    # On JVRC-1 the couple is about the waist and hip pitch axes themselves.
    assert device.robot_force[6 + robot.joint_index("WAIST_P")] == pytest.approx(-35.0, abs=1e-6)
    assert device.robot_force[6 + robot.joint_index("R_HIP_P")] == pytest.approx(17.5, abs=1e-6)


def test_pneumatic_force_is_the_transpose_jacobian_of_the_strap_forces():
    config = PneumaticLumbarConfig(schedule=parse_schedule("on=0.2"))
    plant, device, command = plant_with_device(config)
    hold(plant, command, 1.5)
    data = copy.copy(plant.data)
    mujoco.mj_forward(plant.model, data)
    device.step(data, plant.model.opt.timestep)
    mechanism, robot = device.mechanism, device.robot
    q = pinocchio_configuration(plant)
    pdata = robot.create_data()
    links = [mechanism.trunk_link] * 3 + [mechanism.thigh_links[s] for s in ("right", "left")]
    expected = np.zeros(robot.nv)
    for link, point, force in zip(
        links, mechanism.attachment_points, mechanism.attachment_forces, strict=True
    ):
        jacobian = frame_jacobian(robot, pdata, q, link)
        origin = pdata.oMf[robot.frame_id(link)].translation
        # Linear Jacobian of the anchor point: J_t − [p − o]× J_r.
        lever = pin.skew(point - origin)
        expected += (jacobian[:3] - lever @ jacobian[3:]).T @ force
    assert np.abs(mechanism.attachment_forces).max() > 50.0  # the muscles are pulling
    np.testing.assert_allclose(device.robot_force, expected, atol=1e-8 * np.abs(expected).max())
    # The logged row carries exactly these numbers.
    np.testing.assert_array_equal(device.truth_row()[: robot.nv], device.robot_force)
    # The actuator part is an extension torque at the waist (negative on WAIST_P).
    assert device.actuator_force[6 + robot.joint_index("WAIST_P")] < -10.0
