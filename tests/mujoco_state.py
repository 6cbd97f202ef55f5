"""Conversions between Pinocchio's and MuJoCo's state conventions, for the cross-checks.

Written from the two libraries' documented conventions, independently of exobench's plant:
MuJoCo's free joint has ``qpos = [p, quat wxyz]``, ``qvel = [ṗ (world), ω (body)]`` and its
generalized force is ``[f (world), n (body)]``; Pinocchio's free-flyer has ``q = [p, quat xyzw]``,
``v = [Rᵀ ṗ, ω]`` (both body frame) and ``τ = [f (body), n (body)]``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def pin_to_mujoco(scene, q, v, a):
    """MuJoCo (qpos, qvel, qacc) of a Pinocchio (q, v, a)."""
    model = scene.model
    qpos, qvel, qacc = np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv)
    robot = scene.robot
    joints = slice(robot.base_dofs, None)
    if scene.free_joint:
        rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        qpos[0:3] = q[0:3]
        qpos[3:7] = [q[6], q[3], q[4], q[5]]
        v_lin, omega = v[0:3], v[3:6]
        qvel[0:3] = rotation @ v_lin
        qvel[3:6] = omega
        # Pinocchio's a_lin is d/dt(Rᵀ ṗ) = Rᵀ p̈ − ω × (Rᵀ ṗ).
        qacc[0:3] = rotation @ (a[0:3] + np.cross(omega, v_lin))
        qacc[3:6] = a[3:6]
    qpos[scene.qpos_index] = robot.joint_positions(q)
    qvel[scene.dof_index] = v[joints]
    qacc[scene.dof_index] = a[joints]
    return qpos, qvel, qacc


def mujoco_force_to_pin(scene, q, qfrc):
    """Pinocchio generalized force of a MuJoCo generalized force."""
    robot = scene.robot
    tau = np.zeros(robot.nv)
    if scene.free_joint:
        rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        tau[0:3] = rotation.T @ qfrc[0:3]
        tau[3:6] = qfrc[3:6]
    tau[robot.base_dofs :] = qfrc[scene.dof_index]
    return tau


def random_state(robot, rng):
    """A random configuration inside the joint limits and random velocity and acceleration."""
    lower, upper = robot.joint_position_limits()
    joints = rng.uniform(lower, upper)
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    q = robot.configuration(joints, rng.normal(size=3), quat)
    return q, rng.normal(size=robot.nv), rng.normal(size=robot.nv)


def no_contact_scene(robot, armature):
    """The robot's MuJoCo scene with contacts and constraints off, every joint's armature set."""
    import mujoco

    from exobench.sim.config import JointDynamics, JointDynamicsConfig, SimConfig
    from exobench.sim.scene import build_scene

    config = SimConfig(
        fixed_base=robot.fixed_base,
        joints=JointDynamicsConfig(
            default=JointDynamics(armature_kgm2=armature, damping_Nms_per_rad=0.0)
        ),
    )
    scene = build_scene(robot, config)
    scene.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    scene.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    return scene


def with_armature(robot, armature):
    """The same robot model with ``armature`` on every joint, as MuJoCo's scene has it."""
    from exobench.robot.model import RobotModel

    model = pin.Model(robot.pinocchio)
    model.armature[robot.base_dofs :] = armature
    return RobotModel(
        robot.description,
        model,
        robot.fixed_base,
        robot.meshes,
        robot.soles,
        robot.point_masses,
        robot.joint_names,
    )


def largest_inverse_dynamics_gap(robot, armature, seed, states=20):
    """Pinocchio's RNEA against MuJoCo's ``mj_inverse`` on random states: the largest gap.

    Returns:
        The largest ``|τ_pin − τ_mj| / |τ_pin|`` over the states [-].
    """
    import mujoco

    from exobench.robot.dynamics import inverse_dynamics

    scene = no_contact_scene(robot, armature)
    pin_robot = with_armature(robot, armature)
    data = pin_robot.create_data()
    mj_data = mujoco.MjData(scene.model)
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(states):
        q, v, a = random_state(robot, rng)
        tau = inverse_dynamics(pin_robot, data, q, v, a)
        mj_data.qpos[:], mj_data.qvel[:], mj_data.qacc[:] = pin_to_mujoco(scene, q, v, a)
        mujoco.mj_inverse(scene.model, mj_data)
        tau_mj = mujoco_force_to_pin(scene, q, mj_data.qfrc_inverse)
        worst = max(worst, float(np.linalg.norm(tau - tau_mj) / np.linalg.norm(tau)))
    return worst
