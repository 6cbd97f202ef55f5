"""Pinocchio's dynamics of `RobotModel` against MuJoCo's on the scene built from the same URDF."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from exobench.robot.dynamics import center_of_mass, inverse_dynamics
from exobench.robot.model import RobotModel, load_robot_model
from exobench.sim.config import JointDynamics, JointDynamicsConfig, SimConfig
from exobench.sim.scene import build_scene
from tests.mujoco_state import mujoco_force_to_pin, pin_to_mujoco, random_state

ARMATURE = 0.05


def _no_contact_scene(robot: RobotModel):
    config = SimConfig(
        fixed_base=robot.fixed_base,
        joints=JointDynamicsConfig(
            default=JointDynamics(armature_kgm2=ARMATURE, damping_Nms_per_rad=0.0)
        ),
    )
    scene = build_scene(robot, config)
    scene.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    scene.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    return scene


def _with_armature(robot: RobotModel) -> RobotModel:
    model = pin.Model(robot.pinocchio)
    model.armature[robot.base_dofs :] = ARMATURE
    return RobotModel(
        robot.description,
        model,
        robot.fixed_base,
        robot.meshes,
        robot.soles,
        robot.point_masses,
        robot.joint_names,
    )


@pytest.mark.parametrize("loaded", [False, True], ids=["bare", "point_masses"])
@pytest.mark.parametrize("fixed_base", [False, True], ids=["free_flyer", "fixed_base"])
def test_rnea_equals_mj_inverse(jvrc, jvrc_loaded, loaded, fixed_base):
    robot = jvrc_loaded if loaded else jvrc
    if fixed_base:
        robot = load_robot_model(fixed_base=True, point_masses=robot.point_masses)
    scene = _no_contact_scene(robot)
    pin_robot = _with_armature(robot)
    data = pin_robot.create_data()
    mj_data = mujoco.MjData(scene.model)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, v, a = random_state(robot, rng)
        tau = inverse_dynamics(pin_robot, data, q, v, a)
        mj_data.qpos[:], mj_data.qvel[:], mj_data.qacc[:] = pin_to_mujoco(scene, q, v, a)
        mujoco.mj_inverse(scene.model, mj_data)
        tau_mj = mujoco_force_to_pin(scene, q, mj_data.qfrc_inverse)
        assert np.linalg.norm(tau - tau_mj) <= 1e-6 * np.linalg.norm(tau)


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
