"""The replay's model of the upper body: which joints, and their inertia against MuJoCo's."""

import mujoco
import numpy as np

from exobench.evaluation.exact_replay import upper_body_inertia, upper_body_joints
from exobench.robot.dynamics import mass_matrix
from exobench.sim.config import JointDynamics, JointDynamicsConfig, SimConfig
from exobench.sim.scene import build_scene
from tests.mujoco_state import pin_to_mujoco, random_state


def test_the_upper_body_is_every_joint_off_the_legs(jvrc):
    upper = upper_body_joints(jvrc)
    legs = set(jvrc.group("right_leg")) | set(jvrc.group("left_leg"))
    assert {n for n, u in zip(jvrc.joint_names, upper, strict=True) if not u} == legs


def test_upper_body_inertia_is_mujocos_mass_matrix_block(jvrc):
    armature = 0.07
    config = SimConfig(
        joints=JointDynamicsConfig(default=JointDynamics(armature_kgm2=armature)),
    )
    scene = build_scene(jvrc, config)
    data = mujoco.MjData(scene.model)
    upper = upper_body_joints(jvrc)
    dofs = np.asarray(scene.dof_index)[upper]
    rng = np.random.default_rng(11)
    states = [random_state(jvrc, rng) for _ in range(4)]
    angles = np.array([jvrc.joint_positions(q) for q, _, _ in states])
    ours = upper_body_inertia(jvrc, angles, upper, np.full(jvrc.n_joints, armature))
    full = np.zeros((scene.model.nv, scene.model.nv))
    for (q, v, a), block in zip(states, ours, strict=True):
        data.qpos[:] = pin_to_mujoco(scene, q, v, a)[0]
        mujoco.mj_forward(scene.model, data)
        mujoco.mj_fullM(scene.model, data, full)
        np.testing.assert_allclose(block, full[np.ix_(dofs, dofs)], atol=1e-9)


def test_upper_body_inertia_is_the_block_of_the_whole_mass_matrix_bit_for_bit(jvrc):
    rng = np.random.default_rng(3)
    lower, upper_limits = jvrc.joint_position_limits()
    angles = rng.uniform(lower, upper_limits, size=(5, jvrc.n_joints))
    upper = upper_body_joints(jvrc)
    armature = rng.uniform(0.0, 0.1, jvrc.n_joints)
    rows = jvrc.base_dofs + np.flatnonzero(upper)
    data = jvrc.create_data()
    for block, a in zip(upper_body_inertia(jvrc, angles, upper, armature), angles, strict=True):
        whole = mass_matrix(jvrc, data, jvrc.configuration(a))[np.ix_(rows, rows)]
        np.testing.assert_array_equal(block, whole + np.diag(armature[upper]))
