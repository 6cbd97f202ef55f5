"""Seeded additive Gaussian noise on sensor readings, one independent stream per run.

Every run of an evaluation is a separate experiment with its own sensor noise: step 1 and step
2 must not share a noise sample, or the noise cancels in the subtraction and flatters the
result. A run's stream is spawned from the one seed by a key (NumPy's `SeedSequence`, e.g.
``(condition, step, replay)``), so reruns of a config stay identical while no two runs of it
see the same noise.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from exobench.robot.interface import Sensors, Wrench
from exobench.sim.config import NoiseConfig


class SensorNoise:
    """Adds white Gaussian noise to each channel; the same seed and stream, the same noise.

    Args:
        config: Standard deviation per channel and the seed.
        stream: The run's key among the streams spawned from the seed (``()``: the seed's own).
    """

    def __init__(self, config: NoiseConfig, stream: tuple[int, ...] = ()) -> None:
        self.config = config
        self.stream = stream
        self.rng = self._generator()
        # Every channel off (the default): a reading passes unchanged, as it would channel by
        # channel, without rebuilding it on every control period.
        self._silent = not any(
            value > 0.0 for name, value in config.model_dump().items() if name != "seed"
        )

    def _generator(self) -> np.random.Generator:
        return np.random.default_rng(
            np.random.SeedSequence(self.config.seed, spawn_key=self.stream)
        )

    def reset(self) -> None:
        """Restart the run's noise sequence."""
        self.rng = self._generator()

    def _noisy(self, value: np.ndarray, std: float) -> np.ndarray:
        if std == 0.0:
            return value
        return np.asarray(value + self.rng.normal(0.0, std, size=value.shape), dtype=float)

    def column_std(self, n_joints: int, n_soles: int) -> np.ndarray:
        """Each channel's standard deviation in `Sensors` field order (``time_s`` left out).

        The order `apply` draws in: positions, velocities, torques, each sole's force and
        moment, gyro, accelerometer.
        """
        c = self.config
        per_sole = [c.force_N] * 3 + [c.moment_Nm] * 3
        return np.array(
            [c.encoder_rad] * n_joints
            + [c.joint_velocity_rad_s] * n_joints
            + [c.joint_torque_Nm] * n_joints
            + per_sole * n_soles
            + [c.gyro_rad_s] * 3
            + [c.accelerometer_m_s2] * 3
        )

    def apply_rows(self, values: np.ndarray, n_joints: int, n_soles: int) -> None:
        """`apply` on many readings at once, in place: the same draws, in the same order.

        Args:
            values: (readings x channels) clean readings in `column_std`'s order, one row per
                reading in the order they were taken; noise is added in place.
            n_joints: Joints of the robot.
            n_soles: Soles with an F/T sensor.
        """
        if self._silent or not len(values):
            return
        std = self.column_std(n_joints, n_soles)
        noisy = std > 0.0
        # One reading draws channel after channel, readings one after another: the rows of one
        # block in C order. ``normal(0, σ)`` is ``0 + σ z`` of the same standard normal ``z``.
        draws = self.rng.standard_normal(size=(len(values), int(noisy.sum())))
        values[:, noisy] = values[:, noisy] + (0.0 + std[noisy] * draws)

    def apply(self, sensors: Sensors) -> Sensors:
        """A copy of ``sensors`` with noise added to every enabled channel."""
        if self._silent:
            return sensors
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
