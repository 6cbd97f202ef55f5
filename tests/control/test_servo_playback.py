import numpy as np
import pytest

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
