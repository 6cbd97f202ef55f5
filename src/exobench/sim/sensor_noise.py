"""Seeded additive Gaussian noise on sensor readings."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from exobench.robot.interface import Sensors, Wrench
from exobench.sim.config import NoiseConfig


class SensorNoise:
    """Adds white Gaussian noise to each channel; the same seed gives the same noise.

    Args:
        config: Standard deviation per channel and the seed.
    """

    def __init__(self, config: NoiseConfig) -> None:
        self.config = config
        self.rng = np.random.default_rng(config.seed)

    def reset(self) -> None:
        """Restart the noise sequence from the seed."""
        self.rng = np.random.default_rng(self.config.seed)

    def _noisy(self, value: np.ndarray, std: float) -> np.ndarray:
        if std == 0.0:
            return value
        return np.asarray(value + self.rng.normal(0.0, std, size=value.shape), dtype=float)

    def apply(self, sensors: Sensors) -> Sensors:
        """A copy of ``sensors`` with noise added to every enabled channel."""
        c = self.config
        return replace(
            sensors,
            joint_positions_rad=self._noisy(sensors.joint_positions_rad, c.encoder_rad),
            joint_velocities_rad_s=self._noisy(
                sensors.joint_velocities_rad_s, c.joint_velocity_rad_s
            ),
            joint_torques_Nm=self._noisy(sensors.joint_torques_Nm, c.joint_torque_Nm),
            foot_wrenches={
                side: Wrench(
                    self._noisy(w.force_N, c.force_N), self._noisy(w.moment_Nm, c.moment_Nm)
                )
                for side, w in sensors.foot_wrenches.items()
            },
            gyro_rad_s=self._noisy(sensors.gyro_rad_s, c.gyro_rad_s),
            accelerometer_m_s2=self._noisy(sensors.accelerometer_m_s2, c.accelerometer_m_s2),
        )
