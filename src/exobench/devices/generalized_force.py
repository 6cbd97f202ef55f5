"""The robot's part of a MuJoCo generalized force, in Pinocchio's convention (device truth)."""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@njit(cache=True)
def pinocchio_generalized_into(
    qfrc: FloatArray,
    qpos: FloatArray,
    free_joint: bool,
    dof_index: IntArray,
    out: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through to_pinocchio_generalized
    """`to_pinocchio_generalized` into ``out``, compiled (device truth, every physics step).

    The base's rotation ``R`` comes from its unit quaternion ``(w, x, y, z)`` as MuJoCo's
    ``mju_quat2Mat`` forms it; ``out[0:3] = Rᵀ f``, ``out[3:6] = m``, the joints after.
    """
    base = 0
    if free_joint:
        w, x, y, z = qpos[3], qpos[4], qpos[5], qpos[6]
        ww, wx, wy, wz = w * w, w * x, w * y, w * z
        xx, xy, xz, yy, yz, zz = x * x, x * y, x * z, y * y, y * z, z * z
        r00, r01, r02 = ww + xx - yy - zz, 2 * (xy - wz), 2 * (xz + wy)
        r10, r11, r12 = 2 * (xy + wz), ww - xx + yy - zz, 2 * (yz - wx)
        r20, r21, r22 = 2 * (xz - wy), 2 * (yz + wx), ww - xx - yy + zz
        f0, f1, f2 = qfrc[0], qfrc[1], qfrc[2]
        out[0] = r00 * f0 + r10 * f1 + r20 * f2
        out[1] = r01 * f0 + r11 * f1 + r21 * f2
        out[2] = r02 * f0 + r12 * f1 + r22 * f2
        out[3], out[4], out[5] = qfrc[3], qfrc[4], qfrc[5]
        base = 6
    for i in range(dof_index.size):
        out[base + i] = qfrc[dof_index[i]]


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
    tau = np.zeros(scene.robot.nv)
    pinocchio_generalized_into(
        np.ascontiguousarray(qfrc, dtype=float),
        np.ascontiguousarray(qpos, dtype=float),
        scene.free_joint,
        scene.dof_index,
        tau,
    )
    return tau
