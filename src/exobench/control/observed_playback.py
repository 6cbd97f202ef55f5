"""`ObservedPlaybackController`: servo playback of a motion, with the assist observer alongside.

Step 1 of the evaluation for a device that supports but does not drive the motion (a passive
one): the servos play the motion at its sampled timing while the device acts. The path parameter
is the motion's normalized time, and the assist-torque observer runs on it exactly as inside a
tracker, so that its estimate can be compared with the truth.
"""

from __future__ import annotations

from exobench.control.servo import TrajectoryPlaybackController
from exobench.errors import SimulationError
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.robot.interface import JointCommand, Sensors


class ObservedPlaybackController:
    """Plays a trajectory and observes the assist torque along its normalized time.

    Args:
        playback: The playback of the motion (its ``start_time_s`` is where ``x = 0``).
        observer: The assist-torque observer of the assisted joint (over the same path).
        joint_index: Index of the assisted joint in the joint vectors.
    """

    def __init__(
        self,
        playback: TrajectoryPlaybackController,
        observer: AssistTorqueObserver,
        joint_index: int,
    ) -> None:
        self.playback = playback
        self.observer = observer
        self.joint_index = joint_index
        self._x = 0.0
        self._rate = 0.0
        self._time_s: float | None = None

    @property
    def x(self) -> float:
        """The motion's normalized time [-]."""
        return self._x

    @property
    def x_rate(self) -> float:
        """Its rate over the last control period [1/s]."""
        return self._rate

    @property
    def assist_estimate_Nm(self) -> float:
        """The observer's ``τ̂_ast`` [N·m]."""
        return self.observer.estimate_Nm

    def _path_x(self, time_s: float) -> float:
        duration = self.playback.trajectory.duration_s
        return min(max((time_s - self.playback.start_time_s) / duration, 0.0), 1.0)

    def reset(self, sensors: Sensors) -> None:
        """Arm the playback and start the observer at the current readings."""
        self.playback.reset(sensors)
        self._x, self._rate, self._time_s = self._path_x(sensors.time_s), 0.0, sensors.time_s
        j = self.joint_index
        self.observer.reset(
            self._x, float(sensors.joint_torques_Nm[j]), float(sensors.joint_velocities_rad_s[j])
        )

    def step(self, sensors: Sensors) -> JointCommand:
        """Observe at the motion's current normalized time and command the recorded angles."""
        if self._time_s is None:
            raise SimulationError("ObservedPlaybackController.step called before reset")
        x = self._path_x(sensors.time_s)
        elapsed = sensors.time_s - self._time_s
        self._rate = (x - self._x) / elapsed if elapsed > 0 else 0.0
        self._x, self._time_s = x, sensors.time_s
        j = self.joint_index
        self.observer.step(
            x, float(sensors.joint_torques_Nm[j]), float(sensors.joint_velocities_rad_s[j])
        )
        return self.playback.step(sensors)
