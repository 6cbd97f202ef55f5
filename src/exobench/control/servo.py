"""`TrajectoryPlaybackController`: the servos play back recorded joint angles (Chapter 6)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.errors import SimulationError
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.interface import JointCommand, Sensors

FloatArray = NDArray[np.float64]


class TrajectoryPlaybackController:
    """Commands the trajectory's angles at the sensors' time (linear between samples).

    Before the first sample it holds the first, after the last the last; joints the trajectory
    does not name hold ``rest_rad``.

    Args:
        trajectory: The angles to play back.
        joint_names: All joints of the robot, in command order.
        rest_rad: Angles of the other joints [rad].
        start_time_s: Robot time at which the trajectory's first sample is played [s].
    """

    def __init__(
        self,
        trajectory: JointTrajectory,
        joint_names: tuple[str, ...],
        rest_rad: FloatArray,
        start_time_s: float = 0.0,
    ) -> None:
        self.trajectory = trajectory
        self.index = np.array([joint_names.index(n) for n in trajectory.joint_names])
        self.rest = np.asarray(rest_rad, dtype=float).copy()
        self.start_time_s = start_time_s
        self._offset_s: float | None = None

    def reset(self, sensors: Sensors) -> None:
        """Arm the playback: the first sample plays at ``start_time_s``."""
        self._offset_s = self.start_time_s - float(self.trajectory.times_s[0])

    def step(self, sensors: Sensors) -> JointCommand:
        """The recorded angles at the current time.

        `commands_at`'s law on one time in Python floats: the same doubles (a test compares
        them), at a quarter of the array version's cost on a single time (7 µs against 28).
        """
        offset = self._armed_offset_s()
        times = self.trajectory.times_s
        t = min(max(sensors.time_s - offset, float(times[0])), float(times[-1]))
        i = min(int(np.searchsorted(times, t, side="right")) - 1, times.size - 2)
        w = (t - float(times[i])) / float(times[i + 1] - times[i])
        samples = self.trajectory.positions_rad
        positions = self.rest.copy()
        positions[self.index] = (1.0 - w) * samples[i] + w * samples[i + 1]
        return JointCommand(positions_rad=positions)

    def _armed_offset_s(self) -> float:
        if self._offset_s is None:
            raise SimulationError("TrajectoryPlaybackController called before reset")
        return self._offset_s

    def commands_at(self, times_s: FloatArray) -> FloatArray:
        """The recorded angles at each of the robot's ``times_s``, one row each [rad].

        Raises:
            SimulationError: If called before `reset`.
        """
        offset = self._armed_offset_s()
        times = self.trajectory.times_s
        t = np.clip(np.asarray(times_s, dtype=float) - offset, times[0], times[-1])
        i = np.minimum(np.searchsorted(times, t, side="right") - 1, times.size - 2)
        w = ((t - times[i]) / (times[i + 1] - times[i]))[:, None]
        samples = self.trajectory.positions_rad
        positions = np.tile(self.rest, (t.size, 1))
        positions[:, self.index] = (1.0 - w) * samples[i] + w * samples[i + 1]
        return positions
