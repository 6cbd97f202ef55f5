"""Reference torques along a path: ``f(x)``, what the assisted joints need without the device.

Two models (METHOD.md Chapter 4.3, Eq. 4.10 of the thesis): the quasi-static pendulum
``f(x) = −m g l sin(φ(x) + φ₀)`` of the body above the joint (``m`` and ``l`` from the robot model,
``φ`` the trunk's forward pitch), and the assisted rows of the robot model's inverse dynamics
along ``θ(x)`` with the feet fixed (point masses included; quasi-static by default, or at the
sampled timing). Either is tabulated on a grid and splined, so ``f'(x)`` is continuous.
The sign is METHOD.md's: holding a forward bend needs a negative waist torque on JVRC-1.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.motion.path import JointPath
from exobench.motion.path_table import PathTable
from exobench.robot.dynamics import gravity_torques, inverse_dynamics, mass_matrix
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]
GRAVITY_M_S2 = 9.81


def path_configurations(robot: RobotModel, path: JointPath, x: FloatArray) -> list[FloatArray]:
    """Whole-body configurations along the path, right sole fixed flat at the origin.

    Joints that are not on the path stay at zero.
    """
    joints = np.zeros(robot.n_joints)
    index = robot.joint_indices(list(path.joint_names))
    foot = pin.SE3.Identity()
    data = robot.create_data()
    out = []
    for xi in x:
        joints[index] = path.position(float(xi))
        out.append(configuration_with_foot_fixed(robot, joints, "right_sole", foot, data))
    return out


def inverse_dynamics_reference(
    robot: RobotModel,
    path: JointPath,
    joints: tuple[str, ...],
    samples: int = 401,
    duration_s: float | None = None,
) -> PathTable:
    """``f(x)`` from the robot model's inverse dynamics along the path.

    Only rows that no foot contact enters (the waist, the arms, the neck) are exact without a
    contact model; a hip or knee row would need the split of the weight between the feet.

    Args:
        robot: The robot model, loads included.
        path: ``θ(x)``.
        joints: The assisted joints.
        samples: Grid size.
        duration_s: Timing of the motion for the inertial terms (``ẋ = 1/duration``); None for
            the quasi-static torques (gravity only).

    Returns:
        The tabulated reference.
    """
    x = np.linspace(0.0, 1.0, samples)
    configurations = path_configurations(robot, path, x)
    rows = [robot.base_dofs + robot.joint_index(j) for j in joints]
    data = robot.create_data()
    values = np.zeros((samples, len(joints)))
    if duration_s is None:
        for k, q in enumerate(configurations):
            values[k] = gravity_torques(robot, data, q)[rows]
        return PathTable(joints, x, values)
    model = robot.pinocchio
    rate = 1.0 / duration_s
    h = x[1] - x[0]
    velocities = [
        pin.difference(
            model, configurations[max(k - 1, 0)], configurations[min(k + 1, samples - 1)]
        )
        / (h * (min(k + 1, samples - 1) - max(k - 1, 0)))
        * rate
        for k in range(samples)
    ]
    for k, q in enumerate(configurations):
        lo, hi = max(k - 1, 0), min(k + 1, samples - 1)
        a = (velocities[hi] - velocities[lo]) / (h * (hi - lo)) * rate
        values[k] = inverse_dynamics(robot, data, q, velocities[k], a)[rows]
    return PathTable(joints, x, values)


def pendulum_reference(
    robot: RobotModel, path: JointPath, joint: str, samples: int = 401
) -> PathTable:
    """The thesis's quasi-static pendulum (Eq. 4.10) for one joint.

    ``m`` is the mass carried by the joint (its subtree, point masses included) and ``l``, ``φ₀``
    the distance and forward angle of the subtree's centre of mass from the joint axis, in the
    joint's frame, identified in the path's first posture; ``φ(x)`` is the forward pitch of the
    joint's frame along the path. The pendulum is rigid: when the arms turn relative to the
    trunk along the path (they hang vertically in the built-in lift) it departs from the
    inverse-dynamics rows, which is the approximation the thesis made.

    Args:
        robot: The robot model.
        path: ``θ(x)``.
        joint: The assisted joint (a pitch joint).
        samples: Grid size.

    Returns:
        The tabulated reference.
    """
    model = robot.pinocchio
    data = robot.create_data()
    joint_id = model.getJointId(joint)
    start = path_configurations(robot, path, np.array([0.0]))[0]
    # With subtree CoMs requested, data.com[i] is subtree i's CoM in joint i's frame.
    pin.centerOfMass(model, data, start, True)
    mass = float(data.mass[joint_id])
    offset = np.asarray(data.com[joint_id])
    length = float(np.hypot(offset[0], offset[2]))
    phi0 = float(np.arctan2(offset[0], offset[2]))
    x = np.linspace(0.0, 1.0, samples)
    values = np.zeros((samples, 1))
    for k, q in enumerate(path_configurations(robot, path, x)):
        pin.forwardKinematics(model, data, q)
        rotation = data.oMi[joint_id].rotation
        pitch = float(np.arctan2(rotation[0, 2], rotation[2, 2]))
        values[k, 0] = -mass * GRAVITY_M_S2 * length * np.sin(pitch + phi0)
    return PathTable((joint,), x, values)


def joint_inertia_along_path(
    robot: RobotModel, path: JointPath, joint: str, samples: int = 101
) -> PathTable:
    """The joint-space inertia ``M_jj(q(x))`` of one joint along the path [kg·m²]."""
    x = np.linspace(0.0, 1.0, samples)
    row = robot.base_dofs + robot.joint_index(joint)
    data = robot.create_data()
    values = [mass_matrix(robot, data, q)[row, row] for q in path_configurations(robot, path, x)]
    return PathTable((joint,), x, np.array(values))
