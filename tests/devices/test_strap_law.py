"""The compiled strap law against MuJoCo's own `mj_applyFT` and against the formulas in NumPy.

The reference below is the law the compiled kernel replaced, written again from its formulas
(`LumbarFrameMechanism.apply_forces`) with NumPy and MuJoCo's ``mj_applyFT``: on the same
states both must give the same forces, generalized forces and truth.
"""

import copy

import mujoco
import numpy as np
import pytest

from exobench.devices.config import PneumaticLumbarConfig
from exobench.devices.generalized_force import to_pinocchio_generalized
from exobench.devices.lumbar_frame import HINGE_AXIS, SIDES
from exobench.devices.schedule import parse_schedule
from exobench.devices.strap_law import add_point_wrench, dof_chains
from tests.devices.helpers import plant_with_device
from tests.sim.helpers import hold


@pytest.fixture(scope="module")
def worn():
    """A bent robot holding with the pneumatic device on, pulling."""
    plant, device, command = plant_with_device(
        PneumaticLumbarConfig(schedule=parse_schedule("on=0.1"))
    )
    hold(plant, command, 0.6)
    return plant, device


def _perturbed_states(plant, count: int, seed: int = 0):
    """Copies of the plant's data at nearby random states, kinematics and velocities done."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        data = copy.copy(plant.data)
        data.qpos[:] += rng.normal(scale=0.01, size=plant.model.nq)
        data.qvel[:] += rng.normal(scale=0.5, size=plant.model.nv)
        mujoco.mj_forward(plant.model, data)
        data.qfrc_applied[:] = rng.normal(size=plant.model.nv)
        yield data, rng


def test_point_wrench_is_mj_applyFT_to_the_last_bit(worn):
    plant, _ = worn
    model = plant.model
    chains = dof_chains(model)
    for data, rng in _perturbed_states(plant, 40):
        for body in rng.integers(0, model.nbody, 8):
            force = rng.normal(scale=50.0, size=3)
            moment = np.zeros(3) if body % 2 else rng.normal(scale=5.0, size=3)
            point = data.xpos[body] + rng.normal(scale=0.1, size=3)
            expected = rng.normal(size=model.nv)
            got = expected.copy()
            mujoco.mj_applyFT(model, data, force, moment, point, int(body), expected)
            root = int(model.body_rootid[body])
            add_point_wrench(
                got, data.cdof, data.subtree_com, root, chains[body], point, force, moment
            )
            np.testing.assert_array_equal(got, expected)


def _reference_law(mechanism, model, data, torques):
    """The straps and the hinge drive from their formulas: NumPy and ``mj_applyFT``."""
    qfrc = data.qfrc_applied.copy()
    robot = np.zeros(model.nv)
    actuator = np.zeros(model.nv)
    n = len(mechanism.attachment_names)
    robot_sites, device_sites = mechanism._all_sites[:n], mechanism._all_sites[n:]

    def velocity(site):
        body = model.site_bodyid[site]
        omega, linear = data.cvel[body, :3], data.cvel[body, 3:]
        lever = data.site_xpos[site] - data.subtree_com[model.body_rootid[body]]
        return linear + np.cross(omega, lever)

    forces = []
    for i in range(n):
        k, c, dk, dc = mechanism._gains[i]
        axis = data.xmat[model.site_bodyid[robot_sites[i]]].reshape(3, 3)[:, 2]
        stiffness = k * np.eye(3) + dk * np.outer(axis, axis)
        damping = c * np.eye(3) + dc * np.outer(axis, axis)
        dp = data.site_xpos[device_sites[i]] - data.site_xpos[robot_sites[i]]
        dv = velocity(device_sites[i]) - velocity(robot_sites[i])
        forces.append(stiffness @ dp + damping @ dv)
        point = data.site_xpos[robot_sites[i]]
        mujoco.mj_applyFT(
            model,
            data,
            -forces[i],
            np.zeros(3),
            point,
            int(model.site_bodyid[device_sites[i]]),
            qfrc,
        )
        mujoco.mj_applyFT(
            model,
            data,
            forces[i],
            np.zeros(3),
            point,
            int(model.site_bodyid[robot_sites[i]]),
            robot,
        )
    qfrc += robot
    axis = data.xmat[mechanism.frame_body].reshape(3, 3) @ HINGE_AXIS
    for side, torque in zip(SIDES, torques, strict=True):
        qfrc[mechanism.hinge_dof[side]] += torque
        thigh = mechanism.thigh_bodies[side]
        cuff = data.site_xpos[mechanism._cuff_sites[side]]
        normal = np.cross(data.xmat[thigh].reshape(3, 3)[:, 2], axis)
        normal /= np.linalg.norm(normal)
        hinge = data.xpos[mechanism.arm_bodies[side]]
        force = normal * torque / (np.cross(cuff - hinge, normal) @ axis)
        mujoco.mj_applyFT(model, data, force, np.zeros(3), cuff, thigh, actuator)
        mujoco.mj_applyFT(model, data, -force, np.zeros(3), cuff, mechanism.trunk_body, actuator)
    return np.array(forces), qfrc, robot, actuator


def test_compiled_law_equals_the_reference_on_the_same_states(worn):
    plant, device = worn
    mechanism, model, scene = device.mechanism, plant.model, plant.scene
    compared = 0
    for data, rng in _perturbed_states(plant, 25, seed=1):
        torques = rng.uniform(-40.0, 5.0, size=2)
        if compared % 5 == 0:
            torques[rng.integers(2)] = 0.0  # one side undriven
        forces, qfrc, robot, actuator = _reference_law(mechanism, model, data, torques)
        mechanism.apply_forces(data, torques)
        total, actuated = mechanism.robot_generalized_forces()
        scale = np.abs(qfrc).max()
        np.testing.assert_allclose(mechanism.attachment_forces, forces, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(data.qfrc_applied, qfrc, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(
            total, to_pinocchio_generalized(scene, robot, data.qpos), rtol=0, atol=1e-9 * scale
        )
        np.testing.assert_allclose(
            actuated,
            to_pinocchio_generalized(scene, actuator, data.qpos),
            rtol=0,
            atol=1e-9 * scale,
        )
        assert np.abs(forces).max() > 1.0 and np.abs(actuated).max() > 1.0
        compared += 1
    assert compared == 25


def test_pinocchio_convention_rotates_the_base_force_into_the_body(worn):
    plant, _ = worn
    scene, data = plant.scene, plant.data
    qfrc = np.random.default_rng(2).normal(size=plant.model.nv)
    tau = to_pinocchio_generalized(scene, qfrc, data.qpos)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, data.qpos[3:7])
    np.testing.assert_allclose(tau[:3], rotation.reshape(3, 3).T @ qfrc[:3], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(tau[3:6], qfrc[3:6])
    np.testing.assert_array_equal(tau[6:], qfrc[scene.dof_index])
