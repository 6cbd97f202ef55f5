"""A reading as a table row and back: `sensor_row` and `sensors_from_row` are inverses."""

import numpy as np
import pytest

from exobench.errors import InvalidParameterError
from exobench.experiments.sensor_table import sensor_columns, sensor_row, sensors_from_row
from exobench.robot.interface import Sensors, Wrench


def _reading(robot, rng):
    n = robot.n_joints
    return Sensors(
        time_s=1.25,
        joint_positions_rad=rng.normal(size=n),
        joint_velocities_rad_s=rng.normal(size=n),
        joint_torques_Nm=rng.normal(size=n),
        foot_wrenches={
            side: Wrench(rng.normal(size=3), rng.normal(size=3)) for side in robot.soles
        },
        gyro_rad_s=rng.normal(size=3),
        accelerometer_m_s2=rng.normal(size=3),
    )


def test_a_row_comes_back_as_the_reading_it_was(jvrc):
    reading = _reading(jvrc, np.random.default_rng(2))
    row = sensor_row(reading)
    assert row.shape == (len(sensor_columns(jvrc)),)
    back = sensors_from_row(jvrc, row)
    np.testing.assert_array_equal(sensor_row(back), row)
    assert back.time_s == reading.time_s
    for side, wrench in reading.foot_wrenches.items():
        np.testing.assert_array_equal(back.foot_wrenches[side].force_N, wrench.force_N)
        np.testing.assert_array_equal(back.foot_wrenches[side].moment_Nm, wrench.moment_Nm)
    np.testing.assert_array_equal(back.accelerometer_m_s2, reading.accelerometer_m_s2)
    # The reading owns its arrays: changing the row changes nothing in it.
    row[1] += 1.0
    assert back.joint_positions_rad[0] == reading.joint_positions_rad[0]


def test_a_row_of_another_size_is_refused(jvrc):
    with pytest.raises(InvalidParameterError, match="values"):
        sensors_from_row(jvrc, np.zeros(7))
