"""`FallMonitor`: the sensor-based fall detector over a run's readings, every period."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import Controller
from exobench.estimation.fall_detector import FallDetectorConfig, G, SensorFallDetector
from exobench.experiments.recorder import Recorder
from exobench.experiments.sensor_table import sensor_columns, sensors_from_row
from exobench.robot.interface import FallVerdict, Sensors
from exobench.robot.model import RobotModel


class FallMonitor(Recorder):
    """Feeds every reading to a `SensorFallDetector` for the robot (loads included).

    Beside the controller (a `Recorder`), or over a run's sensor table afterwards (`judge`):
    the detector only reads, so both give the same verdict.

    Args:
        robot: The robot model (its mass and effort limits).
        config: The detector's thresholds.
    """

    def __init__(self, robot: RobotModel, config: FallDetectorConfig | None = None) -> None:
        # A robot on a stand stands on nothing: its soles' loads say nothing of a fall.
        weight = 0.0 if robot.fixed_base else robot.total_mass_kg * G
        self.detector = SensorFallDetector(
            weight, robot.joint_effort_limits(), robot.joint_names, config
        )
        self._robot = robot
        columns = sensor_columns(robot)
        first = columns.index(f"jointTorques_{robot.joint_names[0]}_Nm")
        self._torques = slice(first, first + robot.n_joints)
        self._loads = [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]
        self._gyro = [columns.index(f"baseGyro_{a}_rad_s") for a in "xyz"]
        self._accelerometer = [columns.index(f"baseAccelerometer_{a}_m_s2") for a in "xyz"]

    @property
    def verdict(self) -> FallVerdict:
        """The detector's verdict so far."""
        return self.detector.verdict

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Start from the first reading."""
        self.detector.reset(sensors)

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Take the reading at the end of period ``k``."""
        self.detector.step(sensors)

    def judge(self, table: NDArray[np.float64]) -> FallVerdict:
        """The verdict of a whole run's sensor table (`sensor_columns`; its first row the start).

        Raises:
            InvalidParameterError: If the rows are not this robot's sensor rows.
        """
        self.detector.reset(sensors_from_row(self._robot, table[0]))
        self.take_rows(table[1:])
        return self.verdict

    def take_rows(self, table: NDArray[np.float64]) -> None:
        """`after_command` for each row of a sensor table (`sensor_columns`), in order."""
        detector = self.detector
        # The columns the detector reads, as Python floats once for the whole table (a row's
        # floats cost more than its step); the torque limits over the whole table at once.
        times = table[:, 0].tolist()
        gyro = table[:, self._gyro].tolist()
        accelerometer = table[:, self._accelerometer].tolist()
        # Summed sole by sole from 0, as `SensorFallDetector.step` sums a reading's.
        load = np.zeros(len(table))
        for column in self._loads:
            load = load + table[:, column]
        loads = load.tolist()
        at_limit = detector.joints_at_limit(table[:, self._torques])
        any_at_limit: list[bool] = np.asarray(at_limit.any(axis=1)).tolist()
        for k, time_s in enumerate(times):
            detector.step_values(
                time_s,
                gyro[k],
                accelerometer[k],
                loads[k],
                at_limit[k] if any_at_limit[k] else None,
            )
