import mujoco
import numpy as np
import pytest

from exobench.motion.lift import lift_trajectory
from exobench.motion.path import JointPath
from exobench.motion.reference import (
    inverse_dynamics_reference,
    joint_inertia_along_path,
    path_configurations,
    pendulum_reference,
)
from exobench.robot.model import load_robot_model
from exobench.robot.robot_config import wrist_loads
from exobench.sim.scene import build_scene
from tests.mujoco_state import mujoco_force_to_pin, pin_to_mujoco


@pytest.fixture(scope="module")
def setup():
    robot = load_robot_model(point_masses=wrist_loads(2.0))
    return robot, JointPath(lift_trajectory(robot))


def test_quasi_static_reference_is_mujocos_gravity_at_the_waist(setup):
    robot, path = setup
    reference = inverse_dynamics_reference(robot, path, ("WAIST_P",))
    scene = build_scene(robot)
    data = mujoco.MjData(scene.model)
    row = 6 + robot.joint_index("WAIST_P")
    zero = np.zeros(robot.nv)
    for x in (0.0, 0.1, 0.2, 0.5, 0.8):
        q = path_configurations(robot, path, np.array([x]))[0]
        data.qpos[:] = pin_to_mujoco(scene, q, zero, zero)[0]
        mujoco.mj_forward(scene.model, data)
        gravity = mujoco_force_to_pin(scene, q, data.qfrc_bias)[row]
        assert reference.value(x)[0] == pytest.approx(gravity, abs=1e-6)
    # Bent needs a large negative (extension) torque; upright little.
    assert reference.value(0.0)[0] < -80 and abs(reference.value(0.5)[0]) < 15


def test_timed_reference_adds_small_inertial_terms_and_pendulum_matches_at_start(setup):
    robot, path = setup
    static = inverse_dynamics_reference(robot, path, ("WAIST_P",))
    timed = inverse_dynamics_reference(robot, path, ("WAIST_P",), duration_s=path.duration_s)
    assert np.abs(timed.values - static.values).max() < 5.0
    assert np.abs(timed.values - static.values).max() > 0.01
    pendulum = pendulum_reference(robot, path, "WAIST_P")
    assert pendulum.value(0.0)[0] == pytest.approx(static.value(0.0)[0], rel=1e-9)
    inertia = joint_inertia_along_path(robot, path, "WAIST_P")
    assert np.all(inertia.values > 0.5)
    # Scalar evaluation equals the spline's.
    for x in (0.0, 0.123, 0.5, 1.0):
        value, slope = static.scalar(x)
        assert value == pytest.approx(static.value(x)[0]) and slope == pytest.approx(
            static.slope(x)[0]
        )
