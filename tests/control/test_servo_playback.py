import numpy as np
import pytest

from exobench.control.controller import OpenLoopController
from exobench.control.servo import TrajectoryPlaybackController
from exobench.errors import SimulationError
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.interface import Sensors, Wrench


def _at(t):
    zero = np.zeros(3)
    w = Wrench(zero, zero)
    return Sensors(t, np.zeros(3), np.zeros(3), np.zeros(3), {"right": w, "left": w}, zero, zero)


def test_playback_interpolates_and_holds_the_ends():
    trajectory = JointTrajectory(np.array([0.0, 1.0, 2.0]), ("B",), np.array([[0.0], [1.0], [3.0]]))
    controller = TrajectoryPlaybackController(
        trajectory, ("A", "B", "C"), np.array([5.0, 0, 6.0]), start_time_s=10.0
    )
    with pytest.raises(SimulationError):
        controller.step(_at(0.0))
    controller.reset(_at(0.0))
    for t, expected in ((9.0, 0.0), (10.5, 0.5), (11.25, 1.5), (12.0, 3.0), (20.0, 3.0)):
        np.testing.assert_allclose(controller.step(_at(t)).positions_rad, [5.0, expected, 6.0])


def _scalar_reference(controller, t_robot):
    """The playback's law one time at a time, in Python floats (as `step` computed it before)."""
    times = controller.trajectory.times_s
    t = min(max(t_robot - controller._offset_s, float(times[0])), float(times[-1]))
    i = min(int(np.searchsorted(times, t, side="right")) - 1, times.size - 2)
    w = (t - float(times[i])) / float(times[i + 1] - times[i])
    samples = controller.trajectory.positions_rad
    positions = controller.rest.copy()
    positions[controller.index] = (1.0 - w) * samples[i] + w * samples[i + 1]
    return positions


def test_commands_at_many_times_are_step_at_each_bit_for_bit():
    rng = np.random.default_rng(5)
    times = np.cumsum(rng.uniform(0.004, 0.02, 200))
    trajectory = JointTrajectory(times, ("A", "C"), rng.normal(size=(200, 2)))
    controller = TrajectoryPlaybackController(
        trajectory, ("A", "B", "C"), np.array([0.1, 0.2, 0.3]), start_time_s=0.5
    )
    assert isinstance(controller, OpenLoopController)
    with pytest.raises(SimulationError, match="before reset"):
        controller.commands_at(np.array([0.0]))
    controller.reset(_at(0.0))
    # Before the start, on and between samples, past the end.
    robot_times = np.concatenate([[0.0, 0.5], 0.5 + times - times[0], rng.uniform(0, 5, 300)])
    planned = controller.commands_at(robot_times)
    assert planned.shape == (robot_times.size, 3)
    for t, row in zip(robot_times, planned, strict=True):
        np.testing.assert_array_equal(row, _scalar_reference(controller, float(t)))
        np.testing.assert_array_equal(controller.step(_at(float(t))).positions_rad, row)
