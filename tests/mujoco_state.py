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
