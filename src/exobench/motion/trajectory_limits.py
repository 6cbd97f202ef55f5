"""`check_trajectory_fits`: a recorded trajectory names the robot's joints and stays in its limits.

A trajectory file is read by name; one written for another robot (other joint names), one in
degrees, or one past the joints' limits would otherwise be played: clipped at the limits by the
servos, it gives a motion nobody recorded and a confident evaluation of it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from exobench.errors import format_choices
from exobench.motion.trajectory import JointTrajectory, TrajectoryError
from exobench.robot.model import RobotModel

LIMIT_MARGIN_RAD = 0.02
"""How far past a joint's limit a recorded angle may be (rounding, a settled servo) [rad]."""


def check_trajectory_fits(robot: RobotModel, trajectory: JointTrajectory, path: Path) -> None:
    """Every robot joint is in the trajectory, no other joint is, and every angle is in limits.

    Args:
        robot: The robot that will play it.
        trajectory: The trajectory.
        path: Its file (for the message).

    Raises:
        TrajectoryError: Naming the unknown or missing joints, or the first angle out of its
            limits (and the likely cause: degrees).
    """
    unknown = [n for n in trajectory.joint_names if n not in robot.joint_names]
    if unknown:
        raise TrajectoryError(
            f"{path}: joint {format_choices(unknown)} is not a joint of {robot.description.name}",
            hint=f"its joints: {format_choices(robot.joint_names)}",
        )
    missing = [n for n in robot.joint_names if n not in trajectory.joint_names]
    if missing:
        raise TrajectoryError(
            f"{path}: no column for joint {format_choices(missing)}",
            hint="give every joint of the robot a jointAngles_<joint>_rad column",
        )
    angles = trajectory.columns(robot.joint_names)
    lower, upper = robot.joint_position_limits()
    outside = (angles < lower - LIMIT_MARGIN_RAD) | (angles > upper + LIMIT_MARGIN_RAD)
    if outside.any():
        row, joint = (int(v) for v in np.argwhere(outside)[0])
        name = robot.joint_names[joint]
        value = float(angles[row, joint])
        likely = " (degrees read as radians?)" if np.max(np.abs(angles)) > 2.0 * np.pi else ""
        raise TrajectoryError(
            f"{path}: joint {name} reaches {value:.3g} rad at {trajectory.times_s[row]:g} s, "
            f"past its limits {lower[joint]:.3g} to {upper[joint]:.3g} rad{likely}",
            hint="give the angles in radians, within the robot's joint limits",
        )
