"""Sensor readings as a table: one row per control period, named columns in SI units."""

from __future__ import annotations

import numpy as np

from exobench.errors import InvalidParameterError
from exobench.robot.interface import Sensors, Wrench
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


def sensors_from_row(robot: RobotModel, row: np.ndarray) -> Sensors:
    """The `Sensors` reading of one `sensor_columns` row (`sensor_row`'s inverse).

    Raises:
        InvalidParameterError: If the row is not one of ``robot``'s sensor rows.
    """
    n, sides = robot.n_joints, list(robot.soles)
    values = np.asarray(row, dtype=float)
    if values.shape != (len(sensor_columns(robot)),):
        raise InvalidParameterError(
            f"a sensor row of {robot.description.name} has {len(sensor_columns(robot))} values, "
            f"got shape {values.shape}"
        )
    wrenches_at = 1 + 3 * n
    wrenches = {
        side: Wrench(
            values[wrenches_at + 6 * k : wrenches_at + 6 * k + 3].copy(),
            values[wrenches_at + 6 * k + 3 : wrenches_at + 6 * k + 6].copy(),
        )
        for k, side in enumerate(sides)
    }
    imu_at = wrenches_at + 6 * len(sides)
    return Sensors(
        time_s=float(values[0]),
        joint_positions_rad=values[1 : 1 + n].copy(),
        joint_velocities_rad_s=values[1 + n : 1 + 2 * n].copy(),
        joint_torques_Nm=values[1 + 2 * n : 1 + 3 * n].copy(),
        foot_wrenches=wrenches,
        gyro_rad_s=values[imu_at : imu_at + 3].copy(),
        accelerometer_m_s2=values[imu_at + 3 : imu_at + 6].copy(),
    )
