"""The torques that hold a posture on both soles: static balance, and MuJoCo's settled servos."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.retarget.static_torque_limit import contact_free_joints
from exobench.robot.standing_torques import standing_joint_torques


def _bent(robot):
    from exobench.robot.floating_base import configuration_with_foot_fixed

    joints = np.zeros(robot.n_joints)
    for name, angle in (("WAIST_P", 0.6), ("R_HIP_P", -0.4), ("L_HIP_P", -0.4)):
        joints[robot.joint_index(name)] = angle
    return configuration_with_foot_fixed(robot, joints, "right_sole", pin.SE3.Identity())


def test_the_torques_and_some_sole_wrenches_balance_gravity(jvrc_loaded):
    robot = jvrc_loaded
    q = _bent(robot)
    torques = standing_joint_torques(robot, q)
    model, data = robot.pinocchio, robot.create_data()
    gravity = pin.computeGeneralizedGravity(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    jacobian = np.vstack(
        [
            pin.getFrameJacobian(model, data, robot.frame_id(s.frame), pin.LOCAL)
            for s in robot.soles.values()
        ]
    )
    # Some wrenches f make g = Sᵀτ + J_cᵀ f hold in every row.
    rest = gravity - np.concatenate([np.zeros(6), torques])
    wrenches = np.linalg.lstsq(jacobian.T, rest, rcond=None)[0]
    np.testing.assert_allclose(jacobian.T @ wrenches, rest, atol=1e-6)
    # The contact-free rows are the gravity torques themselves.
    for name in contact_free_joints(robot):
        i = robot.joint_index(name)
        assert torques[i] == pytest.approx(gravity[6 + i], abs=1e-9)


@pytest.mark.slow
def test_mujoco_settles_on_them(jvrc_loaded):
    # Independent truth: the simulated servos, settled with the robot standing, give the same
    # torques where no contact split enters. (Not in the legs: the two feet and the floor close
    # a loop, and the servos' sag leaves internal forces between the feet that friction holds,
    # which no static balance determines: 10 N·m at a hip where the least-norm split says 40.)
    from exobench.sim.config import SimConfig
    from exobench.sim.plant import MujocoPlant
    from exobench.sim.scene import build_scene

    robot = jvrc_loaded
    q = _bent(robot)
    plant = MujocoPlant(build_scene(robot, SimConfig(settle_s=3.0)), q, record_truth=False)
    sensors = plant.read()
    measured = sensors.joint_torques_Nm
    # Where the robot came to rest (the servos and the contacts gave a little).
    w, x, y, z = plant.data.qpos[3:7]
    settled = robot.configuration(
        sensors.joint_positions_rad, plant.data.qpos[0:3], np.array([x, y, z, w])
    )
    expected = standing_joint_torques(robot, settled)
    for name in ("WAIST_P", "R_SHOULDER_P", "L_SHOULDER_P", "R_ELBOW_P"):
        i = robot.joint_index(name)
        assert measured[i] == pytest.approx(expected[i], rel=0.02, abs=0.2)
