"""Pinocchio's dynamics of `RobotModel` against MuJoCo's on the scene built from the same URDF."""

import mujoco
import numpy as np
import pytest

from exobench.robot.dynamics import center_of_mass
from exobench.robot.model import RobotModel, load_robot_model
from tests.mujoco_state import (
    largest_inverse_dynamics_gap,
    no_contact_scene,
    pin_to_mujoco,
    random_state,
    with_armature,
)

ARMATURE = 0.05


def _no_contact_scene(robot: RobotModel):
    return no_contact_scene(robot, ARMATURE)


def _with_armature(robot: RobotModel) -> RobotModel:
    return with_armature(robot, ARMATURE)


@pytest.mark.parametrize("loaded", [False, True], ids=["bare", "point_masses"])
@pytest.mark.parametrize("fixed_base", [False, True], ids=["free_flyer", "fixed_base"])
def test_rnea_equals_mj_inverse(jvrc, jvrc_loaded, loaded, fixed_base):
    robot = jvrc_loaded if loaded else jvrc
    if fixed_base:
        robot = load_robot_model(fixed_base=True, point_masses=robot.point_masses)
    assert largest_inverse_dynamics_gap(robot, ARMATURE, seed=7) <= 1e-6


@pytest.mark.parametrize("loaded", [False, True], ids=["bare", "point_masses"])
def test_total_mass_and_com_agree(jvrc, jvrc_loaded, loaded):
    robot = jvrc_loaded if loaded else jvrc
    scene = _no_contact_scene(robot)
    mj_data = mujoco.MjData(scene.model)
    rng = np.random.default_rng(3)
    q, v, a = random_state(robot, rng)
    mj_data.qpos[:] = pin_to_mujoco(scene, q, v, a)[0]
    mujoco.mj_forward(scene.model, mj_data)
    assert scene.model.body_subtreemass[scene.root_body] == pytest.approx(robot.total_mass_kg)
    np.testing.assert_allclose(
        center_of_mass(robot, robot.create_data(), q),
        mj_data.subtree_com[scene.root_body],
        atol=1e-9,
    )
