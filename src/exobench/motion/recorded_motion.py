"""A recorded motion (a retargeted person's trial) made into the lift–hold–lower sequence.

The protocol of METHOD.md Chapter 6 starts bent, lifts, holds and lowers. A person's lifting
trial goes the other way round (upright, bend, grasp, lift, upright), so the sequence is cut from
it at its deepest point (where the chest is lowest, with the right sole planted): the person's
own lift from there to the end, a hold at the top that blends from the lift's last posture to
the trial's first, and the person's own lowering from the start to the deepest point.

``x`` of `JointPath` is time normalized over the sequence, and a person pauses: before bending,
at the bottom (the grasp) and after rising. Kept as they are, the pauses take up ``x`` where the
posture stays put, and the lift is squeezed into a short stretch of ``x`` where ``θ'(x)`` is
steep, so the tracker's small corrections of ``x`` become large steps of the joint commands. So
the lift and the lowering are each cut to where they move (the joint-space speed above
`MOVING_SHARE` of its peak) and re-timed to a constant joint-space speed over the same moving
duration: every stretch of ``x`` then moves the body alike, as on the built-in lift.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field

from exobench.errors import ExobenchError
from exobench.io.config_file import StrictConfig
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.dynamics import center_of_mass, frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import StandingPosture, solve_standing_posture

FloatArray = NDArray[np.float64]


class RecordedMotionError(ExobenchError):
    """A recorded motion cannot be made into a lift–hold–lower sequence."""


class RecordedMotionConfig(StrictConfig):
    """A motion read from a trajectory file (`exobench retarget`'s ``trajectory.csv``).

    Attributes:
        trajectory: The joint trajectory file (``time_s`` and ``jointAngles_<joint>_rad``).
        hold_duration_s: Duration of the hold at the top [s].
        min_depth_m: How far the chest must go down for the trial to count as a lift [m].
    """

    trajectory: Path
    hold_duration_s: float = Field(default=4.0, gt=0, le=60)
    min_depth_m: float = Field(default=0.1, gt=0)


MOVING_SHARE = 0.05
"""Joint-space speed, as a share of its peak, below which a part of the trial is a pause [-]."""

CHEST_ABOVE_TRUNK_FRAME_M = 0.4
"""Where the chest is on the trunk frame's z axis (the shoulders of a 1.7 m humanoid) [m]."""


def standing_right_sole(robot: RobotModel) -> pin.SE3:
    """Where the right sole is when the robot stands (the anchor of a recorded motion)."""
    standing = solve_standing_posture(robot)
    return frame_placement(robot, robot.create_data(), standing.q, "right_sole")


def trunk_heights(robot: RobotModel, trajectory: JointTrajectory) -> FloatArray:
    """Height of the chest at every sample, the right sole planted where it stands [m].

    The chest, not the waist joint: bending at the waist lowers the chest, not the joint.
    """
    sole = standing_right_sole(robot)
    data = robot.create_data()
    trunk = robot.description.frames.get("trunk", "trunk")
    heights = np.zeros(trajectory.times_s.size)
    for k, joints in enumerate(trajectory.columns(robot.joint_names)):
        q = configuration_with_foot_fixed(robot, joints, "right_sole", sole)
        chest = frame_placement(robot, data, q, trunk).act(
            np.array([0.0, 0.0, CHEST_ABOVE_TRUNK_FRAME_M])
        )
        heights[k] = chest[2]
    return heights


def lift_hold_lower(
    robot: RobotModel, trajectory: JointTrajectory, config: RecordedMotionConfig
) -> JointTrajectory:
    """The lift–hold–lower sequence of a recorded lifting trial (see the module's text).

    Raises:
        RecordedMotionError: If the chest never goes down by ``min_depth_m``.
    """
    heights = trunk_heights(robot, trajectory)
    bottom = int(np.argmin(heights))
    depth = float(min(heights[0], heights[-1]) - heights[bottom])
    if depth < config.min_depth_m or bottom in (0, heights.size - 1):
        raise RecordedMotionError(
            f"the recorded motion does not bend and rise again (the chest goes down "
            f"{100 * depth:.0f} cm; a lift needs {100 * config.min_depth_m:.0f} cm)",
            hint="give the trajectory of a lifting trial (exobench retarget's trajectory.csv)",
        )
    joints = trajectory.columns(robot.joint_names)
    times = trajectory.times_s
    rate = 1.0 / float(np.median(np.diff(times)))
    lift = uniform_speed(joints[bottom:])
    lower = uniform_speed(joints[: bottom + 1])
    n_hold = max(round(config.hold_duration_s * rate), 2)
    blend = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0.0, 1.0, n_hold))[:, None]
    hold = (1.0 - blend) * lift[-1] + blend * lower[0]
    positions = np.vstack([lift, hold[1:], lower[1:]])
    new_times = np.arange(positions.shape[0]) / rate
    t_lift = (lift.shape[0] - 1) / rate
    t_hold = t_lift + (n_hold - 1) / rate
    phases = (
        ("lift", 0.0, t_lift),
        ("hold", t_lift, t_hold),
        ("lower", t_hold, float(new_times[-1])),
    )
    return JointTrajectory(new_times, robot.joint_names, positions, phases)


def uniform_speed(samples: FloatArray) -> FloatArray:
    """A part of a motion cut to where it moves and re-timed to constant joint-space speed.

    Args:
        samples: (samples x joints) evenly timed joint angles [rad].

    Returns:
        The moving part, as many samples as it had, evenly spaced in joint-space arc length [rad].
    """
    steps = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    if steps.size == 0 or steps.max() <= 0.0:
        return samples
    moving = np.flatnonzero(steps > MOVING_SHARE * steps.max())
    first, last = int(moving[0]), int(moving[-1]) + 1
    part = samples[first : last + 1]
    arc = np.concatenate([[0.0], np.cumsum(steps[first:last])])
    even = np.linspace(0.0, arc[-1], part.shape[0])
    # Arc length is increasing but may stall on a sample that does not move; keep the first.
    keep = np.concatenate([[True], np.diff(arc) > 0])
    return np.column_stack(
        [np.interp(even, arc[keep], part[keep, j]) for j in range(part.shape[1])]
    )


def recorded_start(robot: RobotModel, sequence: JointTrajectory) -> StandingPosture:
    """The robot at the sequence's first sample, right sole where it stands when upright."""
    sole = standing_right_sole(robot)
    data = robot.create_data()
    joints = sequence.columns(robot.joint_names)[0]
    q = configuration_with_foot_fixed(robot, joints, "right_sole", sole)
    centers = [frame_placement(robot, data, q, f"{side}_sole").translation for side in robot.soles]
    return StandingPosture(
        q=q,
        joint_positions=joints,
        com_m=center_of_mass(robot, data, q),
        support_center_m=np.mean(centers, axis=0),
    )
