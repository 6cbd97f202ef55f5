"""`standing_joint_torques`: the motor torques that hold a posture at rest on both soles.

At rest, ``g(q) = Sᵀ τ + Σ J_cᵀ f_c`` (METHOD.md's standard form with ``v = v̇ = 0``). The six
floating-base rows carry no motor torque, so they fix what the contact wrenches must do:
``J_c,baseᵀ f = g_base``, six equations for the two soles' twelve wrench components. Two soles
are statically indeterminate; the least-norm wrenches are taken. Their split does not enter the
rows of the joints that no contact enters, which are exact; the legs' rows are a fair guess only:
the feet and the floor close a loop, and a real or simulated robot holds internal forces between
its feet that no static balance determines. The joint rows then give
``τ = g_joints − J_c,jointsᵀ f``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import RobotModelError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def standing_joint_torques(robot: RobotModel, q: FloatArray) -> FloatArray:
    """Joint torques that hold ``q`` at rest with both soles on the floor [N·m], joint order.

    Args:
        robot: The robot model (point masses included).
        q: The configuration.

    Raises:
        RobotModelError: If the model has a fixed base.
    """
    if robot.fixed_base:
        raise RobotModelError("a fixed-base robot stands on its base, not on its soles")
    model, data = robot.pinocchio, robot.create_data()
    gravity = np.asarray(pin.computeGeneralizedGravity(model, data, q), dtype=float)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    jacobian = np.vstack(
        [
            pin.getFrameJacobian(model, data, robot.frame_id(sole.frame), pin.LOCAL)
            for sole in robot.soles.values()
        ]
    )
    base = robot.base_dofs
    wrenches = np.linalg.lstsq(jacobian[:, :base].T, gravity[:base], rcond=None)[0]
    torques: FloatArray = gravity[base:] - jacobian[:, base:].T @ wrenches
    return torques
