"""Where the floating base is when a foot stays put: the base pose that a joint posture implies."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def configuration_with_foot_fixed(
    model: RobotModel,
    joints: FloatArray,
    foot_frame: str,
    foot_placement: pin.SE3,
    data: pin.Data | None = None,
) -> FloatArray:
    """The configuration whose joint angles are ``joints`` and whose foot sits at a placement.

    Args:
        model: A free-flyer robot model.
        joints: Joint angles in joint order [rad].
        foot_frame: The frame that stays put (e.g. ``right_sole``).
        foot_placement: Its placement in the world.
        data: Model data to work in (a loop over many postures passes one; None: a new one).

    Returns:
        The configuration ``q`` (base pose solved, joints as given).
    """
    data = data if data is not None else model.create_data()
    q = model.configuration(np.asarray(joints, dtype=float))
    pin.framesForwardKinematics(model.pinocchio, data, q)
    # With the base at the origin, oMf is the foot's placement relative to the base.
    base = foot_placement * data.oMf[model.frame_id(foot_frame)].inverse()
    quat = pin.Quaternion(base.rotation).coeffs()  # x, y, z, w
    return model.configuration(np.asarray(joints, dtype=float), base.translation, quat)
