"""The robot's part of a MuJoCo generalized force, in Pinocchio's convention (device truth)."""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]


def to_pinocchio_generalized(scene: Scene, qfrc: FloatArray, qpos: FloatArray) -> FloatArray:
    """The robot's part of a MuJoCo generalized force, in Pinocchio's convention.

    MuJoCo's free joint takes a force in world axes and a moment in body axes; Pinocchio's
    free-flyer takes both in body axes. Joint rows are reordered to `RobotModel.joint_names`.

    Args:
        scene: The scene (for the index maps).
        qfrc: A MuJoCo generalized force (size ``nv`` of the scene).
        qpos: The MuJoCo configuration it was computed at.

    Returns:
        The generalized force on the robot (size ``nv`` of the robot model).
    """
    robot = scene.robot
    tau = np.zeros(robot.nv)
    if scene.free_joint:
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, qpos[3:7])
        tau[0:3] = rotation.reshape(3, 3).T.dot(qfrc[0:3])
        tau[3:6] = qfrc[3:6]
    tau[robot.base_dofs :] = qfrc[scene.dof_index]
    return tau
