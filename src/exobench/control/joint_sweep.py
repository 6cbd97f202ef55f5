"""`JointSweepController`: every joint swept about a posture, each at its own frequency.

The calibration of a robot on a stand moves each joint through slow sinusoids, so that the
friction (which needs motion in both directions) and the armature (which needs acceleration)
show in its torque readings. Each joint gets its own frequency, so one run sweeps them all and
their motions stay uncorrelated. The sweep fades in over its first period, so that nothing jerks.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.errors import SimulationError
from exobench.robot.interface import JointCommand, Sensors

FloatArray = NDArray[np.float64]


class JointSweepController:
    """Commands ``θ₀ + a sin(2π f t)`` per joint, faded in over the slowest period.

    Args:
        center_rad: ``θ₀`` per joint [rad].
        amplitude_rad: ``a`` per joint [rad] (0: the joint is held).
        frequency_hz: ``f`` per joint [Hz].
    """

    def __init__(
        self, center_rad: FloatArray, amplitude_rad: FloatArray, frequency_hz: FloatArray
    ) -> None:
        self.center = np.asarray(center_rad, dtype=float).copy()
        self.amplitude = np.asarray(amplitude_rad, dtype=float).copy()
        self.frequency = np.asarray(frequency_hz, dtype=float).copy()
        if not (self.center.shape == self.amplitude.shape == self.frequency.shape):
            raise SimulationError("a sweep needs one centre, amplitude and frequency per joint")
        moving = self.frequency[self.amplitude > 0]
        self.fade_s = float(1.0 / moving.min()) if moving.size else 0.0
        self._start_s = 0.0
        self._started = False

    def reset(self, sensors: Sensors) -> None:
        """Start the sweep at the current time."""
        if sensors.joint_positions_rad.shape != self.center.shape:
            raise SimulationError(
                f"sweep has {self.center.size} joints, the robot {sensors.joint_positions_rad.size}"
            )
        self._start_s = sensors.time_s
        self._started = True

    def step(self, sensors: Sensors) -> JointCommand:
        """The command for this control period."""
        if not self._started:
            raise SimulationError("JointSweepController.step called before reset")
        t = sensors.time_s - self._start_s
        fade = min(t / self.fade_s, 1.0) if self.fade_s > 0 else 1.0
        # The fade is a smooth ramp (zero slope at both ends): no step in speed at the start.
        weight = fade * fade * (3.0 - 2.0 * fade)
        angles = self.center + weight * self.amplitude * np.sin(2.0 * np.pi * self.frequency * t)
        return JointCommand(positions_rad=angles)
