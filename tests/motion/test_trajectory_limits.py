"""A recorded trajectory must name the robot's joints and stay in their limits."""

import numpy as np
import pytest

from exobench.motion.trajectory import JointTrajectory, TrajectoryError
from exobench.motion.trajectory_limits import check_trajectory_fits


def _trajectory(robot, positions=None, names=None):
    times = np.linspace(0.0, 1.0, 5)
    lower, upper = robot.joint_position_limits()
    middle = np.where(np.isfinite(lower + upper), 0.5 * (lower + upper), 0.0)
    values = np.repeat(middle[None], times.size, axis=0) if positions is None else positions
    return JointTrajectory(times, tuple(names or robot.joint_names), values)


def test_a_trajectory_inside_the_limits_fits(jvrc, tmp_path):
    check_trajectory_fits(jvrc, _trajectory(jvrc), tmp_path / "t.csv")


def test_another_robots_joints_and_missing_joints_are_named(jvrc, tmp_path):
    names = list(jvrc.joint_names)
    names[3] = "TAIL"
    with pytest.raises(TrajectoryError, match="joint TAIL is not a joint of JVRC-1"):
        check_trajectory_fits(jvrc, _trajectory(jvrc, names=names), tmp_path / "t.csv")
    fewer = _trajectory(jvrc)
    short = JointTrajectory(fewer.times_s, fewer.joint_names[1:], fewer.positions_rad[:, 1:])
    with pytest.raises(TrajectoryError, match=f"no column for joint {jvrc.joint_names[0]}"):
        check_trajectory_fits(jvrc, short, tmp_path / "t.csv")


def test_degrees_are_refused_with_the_likely_cause(jvrc, tmp_path):
    inside = _trajectory(jvrc)
    degrees = _trajectory(jvrc, positions=np.degrees(inside.positions_rad) + 30.0)
    with pytest.raises(TrajectoryError, match=r"past its limits .* \(degrees read as radians\?\)"):
        check_trajectory_fits(jvrc, degrees, tmp_path / "t.csv")
