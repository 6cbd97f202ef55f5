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
`MOVING_SHARE` of its peak) and re-timed along their joint-space arc length over the same moving
duration with the built-in lift's cosine profile: every stretch of ``x`` in the middle moves the
body alike, and each part starts and ends at rest (a constant speed started and stopped in one
control period, and the jolt at the end of the rise set the upright robot rocking).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field

from exobench.errors import ExobenchError
from exobench.io.config_file import StrictConfig
from exobench.io.timeseries import read_timeseries_csv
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
        own_share: A CSV (``time_s`` on the trajectory's time base, ``own_share``) of the
            person's own share of the torque the assisted joint needs along the trial
            (`exobench chain` writes it from the human analysis); the vector field's curve is
            then the rest, what the device must give (see `VectorFieldControllerConfig`).
        max_pace: The fastest the vector-field tracker may move along the sequence, as a
            multiple of the sequence's own pace (its duration's inverse, in ``x`` per second):
            the retargeting checked the motion's balance at its own timing, and driven faster
            (the tracker's own cap, 0.1 /s, is 1.3 times a retargeted stoop's pace) the upright
            robot tipped onto its toes at the end of the rise and rocked heel to toe. The
            default, 0.6, leaves the balance margin that the servos' sag under load takes
            (the robot's measured CoM runs 1–3 cm ahead of the plan): the retargeted stoop's
            chain gave 3.75 % RMS at 1, 3.35 % at 0.8, 1.41 % at 0.6 and 1.36 % at 0.5 [-].
    """

    trajectory: Path
    hold_duration_s: float = Field(default=4.0, gt=0, le=60)
    min_depth_m: float = Field(default=0.1, gt=0)
    own_share: Path | None = None
    max_pace: float = Field(default=0.6, gt=0.0, le=10.0)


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
        q = configuration_with_foot_fixed(robot, joints, "right_sole", sole, data)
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
    return lift_hold_lower_frames(robot, trajectory, config)[0]


def lift_hold_lower_frames(
    robot: RobotModel, trajectory: JointTrajectory, config: RecordedMotionConfig
) -> tuple[JointTrajectory, FloatArray]:
    """`lift_hold_lower`, and for each of its samples the recording's sample it comes from.

    Returns:
        The sequence, and its samples' (fractional) indices into ``trajectory`` (NaN in the
        hold, which blends the lift's last posture into the trial's first).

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
    lift_frames = bottom + moving_part_frames(joints[bottom:])
    lower_frames = moving_part_frames(joints[: bottom + 1])
    lift, lower = at_frames(joints, lift_frames), at_frames(joints, lower_frames)
    n_hold = max(round(config.hold_duration_s * rate), 2)
    blend = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0.0, 1.0, n_hold))[:, None]
    hold = (1.0 - blend) * lift[-1] + blend * lower[0]
    positions = np.vstack([lift, hold[1:], lower[1:]])
    frames = np.concatenate([lift_frames, np.full(n_hold - 1, np.nan), lower_frames[1:]])
    new_times = np.arange(positions.shape[0]) / rate
    t_lift = (lift.shape[0] - 1) / rate
    t_hold = t_lift + (n_hold - 1) / rate
    phases = (
        ("lift", 0.0, t_lift),
        ("hold", t_lift, t_hold),
        ("lower", t_hold, float(new_times[-1])),
    )
    return JointTrajectory(new_times, robot.joint_names, positions, phases), frames


def own_share_along(trajectory: JointTrajectory, frames: FloatArray, own_share: Path) -> FloatArray:
    """The person's own share at each sample of a sequence (`lift_hold_lower_frames`).

    The hold, which no recording sample gives, goes linearly from the lift's last value to the
    lowering's first.

    Raises:
        RecordedMotionError: If the file is not a ``time_s, own_share`` table.
    """
    try:
        columns, values = read_timeseries_csv(own_share)
    except (OSError, ValueError) as error:
        raise RecordedMotionError(
            f"cannot read the own-share table {own_share}: {error}",
            hint="give a CSV with the columns time_s and own_share",
        ) from error
    if "time_s" not in columns or "own_share" not in columns:
        raise RecordedMotionError(
            f"{own_share} has no time_s and own_share columns",
            hint="write it with exobench chain, or as a CSV with those two columns",
        )
    t, share_in = values[:, columns.index("time_s")], values[:, columns.index("own_share")]
    index = np.arange(trajectory.times_s.size, dtype=float)
    times = np.interp(frames, index, trajectory.times_s)
    share = np.interp(times, t, np.clip(share_in, 0.0, 1.0))
    known = np.isfinite(frames)
    positions = np.arange(share.size)
    filled: FloatArray = np.interp(positions, positions[known], share[known])
    return filled


def moving_part_frames(samples: FloatArray) -> FloatArray:
    """Where `eased_speed` samples a part of a motion: fractional indices into ``samples``.

    The part is cut to where it moves (joint-space speed above `MOVING_SHARE` of its peak) and
    sampled as many times as it has samples along its joint-space arc length with the built-in
    lift's cosine profile, ``s(u) = (1 − cos πu)/2``: evenly in the middle, from and to rest at
    its ends (constant speed started and stopped the motion in one period, and the jolt at the
    lift's end set the upright robot rocking on its soles).
    """
    steps = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    if steps.size == 0 or steps.max() <= 0.0:
        return np.arange(samples.shape[0], dtype=float)
    moving = np.flatnonzero(steps > MOVING_SHARE * steps.max())
    first, last = int(moving[0]), int(moving[-1]) + 1
    arc = np.concatenate([[0.0], np.cumsum(steps[first:last])])
    even = arc[-1] * (0.5 - 0.5 * np.cos(np.pi * np.linspace(0.0, 1.0, last - first + 1)))
    # Arc length is increasing but may stall on a sample that does not move; keep the first.
    keep = np.concatenate([[True], np.diff(arc) > 0])
    index = np.arange(first, last + 1, dtype=float)
    frames: FloatArray = np.interp(even, arc[keep], index[keep])
    return frames


def at_frames(samples: FloatArray, frames: FloatArray) -> FloatArray:
    """``samples`` linearly interpolated at fractional indices ``frames``."""
    index = np.arange(samples.shape[0], dtype=float)
    return np.column_stack(
        [np.interp(frames, index, samples[:, j]) for j in range(samples.shape[1])]
    )


def eased_speed(samples: FloatArray) -> FloatArray:
    """A part of a motion cut to where it moves and re-timed along its joint-space arc length.

    The built-in lift's cosine profile (`moving_part_frames`): from rest, evenly through the
    middle, to rest.

    Args:
        samples: (samples x joints) evenly timed joint angles [rad].

    Returns:
        The moving part, as many samples as it had, evenly spaced in joint-space arc length [rad].
    """
    return at_frames(samples, moving_part_frames(samples))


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
