"""The standing posture: knees slightly bent, trunk upright, feet flat, CoM over the feet."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from exobench.errors import RobotModelError
from exobench.robot.dynamics import center_of_mass, frame_placement
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class StandingPosture:
    """A solved standing posture.

    Attributes:
        q: Configuration, soles on the ground plane ``z = 0`` for a free-flyer model.
        joint_positions: Its joint angles [rad].
        com_m: Centre of mass [m].
        support_center_m: Midpoint of the two sole centres [m].
    """

    q: FloatArray
    joint_positions: FloatArray
    com_m: FloatArray
    support_center_m: FloatArray


def solve_standing_posture(
    model: RobotModel,
    knee_rad: float | None = None,
    *,
    pelvis_pitch_rad: float = 0.0,
    joints_rad: dict[str, float] | None = None,
) -> StandingPosture:
    """Solve a balanced posture of a biped with both feet flat on the floor.

    The knees are set to ``knee_rad`` and the pelvis is pitched forward by ``pelvis_pitch_rad``;
    in each leg hip and ankle pitch satisfy ``hip + knee + ankle = −pelvis_pitch`` so that the
    soles stay flat, and the hip pitch is found (Brent's method) that puts the centre of mass,
    point masses included, straight above the midpoint of the soles. The base is then lowered
    until the soles touch ``z = 0``. With the defaults this is the standing posture: trunk
    upright, knees slightly bent.

    Args:
        model: The robot (its description must name legs and soles).
        knee_rad: Knee flexion [rad]; the description's ``stand`` posture's when omitted.
        pelvis_pitch_rad: Forward pitch of the pelvis [rad] (all pitch axes +y).
        joints_rad: Other joint angles [rad], applied over the description's standing ones.

    Returns:
        The posture.

    Raises:
        RobotModelError: If the description lacks legs or soles, or no posture balances.
    """
    description = model.description
    if set(description.legs) != {"right", "left"} or set(model.soles) != {"right", "left"}:
        raise RobotModelError(
            f"{description.name}: a standing posture needs right and left legs and soles",
            hint="add 'legs' and 'soles' to the robot description",
        )
    knee = description.postures["stand"].knee_rad if knee_rad is None else knee_rad
    joints = np.zeros(model.n_joints)
    lower, upper = model.joint_position_limits()
    for name, angle in {**description.standing_joints_rad, **(joints_rad or {})}.items():
        joints[model.joint_index(name)] = angle
    legs = [
        model.joint_indices([leg.hip, leg.knee, leg.ankle]) for leg in description.legs.values()
    ]
    data = model.create_data()

    def posture(hip: float) -> FloatArray:
        q_joints = joints.copy()
        for hip_i, knee_i, ankle_i in legs:
            ankle = -pelvis_pitch_rad - hip - knee
            q_joints[hip_i], q_joints[knee_i], q_joints[ankle_i] = hip, knee, ankle
        half = pelvis_pitch_rad / 2.0
        return model.configuration(q_joints, None, np.array([0.0, np.sin(half), 0.0, np.cos(half)]))

    def support_center(q: FloatArray) -> FloatArray:
        right = frame_placement(model, data, q, "right_sole").translation
        left = frame_placement(model, data, q, "left_sole").translation
        return np.asarray((right + left) / 2.0, dtype=float)

    def com_offset(hip: float) -> float:
        q = posture(hip)
        return float(center_of_mass(model, data, q)[0] - support_center(q)[0])

    hip_index = legs[0][0]
    low = max(lower[hip_index], -knee - pelvis_pitch_rad - 0.8)
    high = min(upper[hip_index], 0.5)
    try:
        hip = brentq(com_offset, low, high, xtol=1e-10)
    except ValueError:
        raise RobotModelError(
            f"no hip angle in [{low:.2f}, {high:.2f}] rad balances the robot at knee {knee} rad",
            hint="choose a smaller knee bend",
        ) from None
    q = posture(hip)
    if not model.fixed_base:
        q[2] -= support_center(q)[2]
    q_joints = model.joint_positions(q)
    if np.any(q_joints < lower - 1e-9) or np.any(q_joints > upper + 1e-9):
        bad = [
            model.joint_names[i]
            for i in np.flatnonzero((q_joints < lower - 1e-9) | (q_joints > upper + 1e-9))
        ]
        raise RobotModelError(f"the standing posture violates the limits of {', '.join(bad)}")
    return StandingPosture(
        q=q,
        joint_positions=q_joints,
        com_m=center_of_mass(model, data, q),
        support_center_m=support_center(q),
    )
