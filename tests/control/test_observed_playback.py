"""`ObservedPlaybackController`: the motion played at its timing, the observer alongside."""

import numpy as np
import pytest

from exobench.control.controller import PathFollower
from exobench.control.observed_playback import ObservedPlaybackController
from exobench.control.servo import TrajectoryPlaybackController
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.motion.path_table import PathTable
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.interface import Sensors, Wrench

X = np.linspace(0.0, 1.0, 51)
NEED = PathTable(("A",), X, -40.0 + 30.0 * X)


def _sensors(t, torque):
    zero = np.zeros(3)
    w = Wrench(zero, zero)
    return Sensors(t, np.zeros(1), np.zeros(1), np.array([torque]), {"r": w}, zero, zero)


def test_x_is_the_motions_normalized_time_and_the_observer_sees_the_device():
    trajectory = JointTrajectory(X * 4.0, ("A",), (0.5 * X)[:, None])
    playback = TrajectoryPlaybackController(trajectory, ("A",), np.zeros(1), start_time_s=1.0)
    controller = ObservedPlaybackController(
        playback, AssistTorqueObserver(NEED, None, 50.0, 0.005), 0
    )
    assert isinstance(controller, PathFollower)
    controller.reset(_sensors(0.0, -40.0))
    device = -15.0
    for k in range(600):
        t = k * 0.005
        x = min(max((t - 1.0) / 4.0, 0.0), 1.0)
        command = controller.step(_sensors(t, NEED.scalar(x)[0] - device))
        assert controller.x == pytest.approx(x)
        np.testing.assert_allclose(command.positions_rad, [0.5 * x], atol=1e-12)
    assert controller.x_rate == pytest.approx(0.25)  # mid-motion: 1/4 s⁻¹
    # Quasi-static: the estimate lags f(x) − τ_j by the observer's filter only.
    assert controller.assist_estimate_Nm == pytest.approx(device, abs=0.2)
