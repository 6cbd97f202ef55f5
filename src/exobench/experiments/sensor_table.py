"""Sensor readings as a table: one row per control period, named columns in SI units."""

from __future__ import annotations

import numpy as np

from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel


def sensor_columns(robot: RobotModel) -> list[str]:
    """CSV columns of one `Sensors` row (Eurobench-style names, SI units)."""
    columns = ["time_s"]
    columns += [f"jointAngles_{n}_rad" for n in robot.joint_names]
    columns += [f"jointVelocities_{n}_rad_s" for n in robot.joint_names]
    columns += [f"jointTorques_{n}_Nm" for n in robot.joint_names]
    for side in robot.soles:
        columns += [f"{side}FootWrench_f{a}_N" for a in "xyz"]
        columns += [f"{side}FootWrench_m{a}_Nm" for a in "xyz"]
    columns += [f"baseGyro_{a}_rad_s" for a in "xyz"]
    columns += [f"baseAccelerometer_{a}_m_s2" for a in "xyz"]
    return columns


def sensor_row(sensors: Sensors) -> np.ndarray:
    """One `Sensors` reading flattened in `sensor_columns` order."""
    parts: list[np.ndarray] = [
        np.array([sensors.time_s]),
        sensors.joint_positions_rad,
        sensors.joint_velocities_rad_s,
        sensors.joint_torques_Nm,
    ]
    for wrench in sensors.foot_wrenches.values():
        parts += [wrench.force_N, wrench.moment_Nm]
    parts += [sensors.gyro_rad_s, sensors.accelerometer_m_s2]
    return np.concatenate(parts)
