"""exobench's dynamics helpers against finite differences and analytic facts."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import RobotModelError
from exobench.robot.dynamics import (
    base_rows,
    center_of_mass,
    center_of_mass_jacobian,
    frame_jacobian,
    frame_placement,
    gravity_torques,
    inverse_dynamics,
    joint_rows,
    mass_matrix,
)
from exobench.robot.model import load_robot_model
from tests.mujoco_state import random_state

EPS = 1e-7


def _tangent_step(robot, q, i):
    dv = np.zeros(robot.nv)
    dv[i] = EPS
    return pin.integrate(robot.pinocchio, q, dv)


@pytest.mark.parametrize("frame", ["right_wrist", "right_sole", "imu_gyrometer", "load_left_wrist"])
def test_frame_jacobian_matches_finite_differences(jvrc_loaded, frame):
    robot = jvrc_loaded
    data = robot.create_data()
    q = random_state(robot, np.random.default_rng(1))[0]
    jacobian = frame_jacobian(robot, data, q, frame)
    base = frame_placement(robot, data, q, frame)
    numeric = np.zeros_like(jacobian)
    for i in range(robot.nv):
        moved = frame_placement(robot, data, _tangent_step(robot, q, i), frame)
        numeric[:3, i] = (moved.translation - base.translation) / EPS
        # World-aligned angular velocity: log of the world-frame rotation increment.
        numeric[3:, i] = pin.log3(moved.rotation @ base.rotation.T) / EPS
    np.testing.assert_allclose(jacobian, numeric, atol=2e-6)


def test_com_jacobian_matches_finite_differences(jvrc_loaded):
    robot = jvrc_loaded
    data = robot.create_data()
    q = random_state(robot, np.random.default_rng(2))[0]
    jacobian = center_of_mass_jacobian(robot, data, q)
    com = center_of_mass(robot, data, q)
    numeric = np.column_stack(
        [
            (center_of_mass(robot, data, _tangent_step(robot, q, i)) - com) / EPS
            for i in range(robot.nv)
        ]
    )
    np.testing.assert_allclose(jacobian, numeric, atol=2e-6)


def test_gravity_is_inverse_dynamics_at_rest_and_base_rows_carry_the_weight(jvrc_loaded):
    robot = jvrc_loaded
    data = robot.create_data()
    q = random_state(robot, np.random.default_rng(4))[0]
    zero = np.zeros(robot.nv)
    gravity = gravity_torques(robot, data, q)
    np.testing.assert_allclose(gravity, inverse_dynamics(robot, data, q, zero, zero), atol=1e-10)
    # At rest the base rows hold the whole weight: the base force in world axes is m g upward.
    rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    force_world = rotation @ base_rows(robot, gravity)[:3]
    np.testing.assert_allclose(
        force_world, [0, 0, robot.total_mass_kg * 9.81], rtol=1e-9, atol=1e-9
    )
    assert joint_rows(robot, gravity).shape == (robot.n_joints,)


def test_mass_matrix_is_symmetric_and_consistent_with_rnea(jvrc):
    data = jvrc.create_data()
    q, _, a = random_state(jvrc, np.random.default_rng(5))
    matrix = mass_matrix(jvrc, data, q)
    np.testing.assert_allclose(matrix, matrix.T)
    zero = np.zeros(jvrc.nv)
    tau = inverse_dynamics(jvrc, data, q, zero, a) - inverse_dynamics(jvrc, data, q, zero, zero)
    np.testing.assert_allclose(matrix @ a, tau, atol=1e-9)


def test_fixed_base_has_no_base_rows():
    robot = load_robot_model(fixed_base=True)
    with pytest.raises(RobotModelError, match="fixed-base"):
        base_rows(robot, np.zeros(robot.nv))
