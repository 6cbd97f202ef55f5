"""Step 3 with known answers: assist = torque without − torque with, truth brought to the times."""

import numpy as np
import pytest

from exobench.errors import SimulationError
from exobench.evaluation.assist_extraction import device_force_at, extract_assist

COLUMNS = ["time_s", "jointAngles_A_rad", "jointTorques_A_Nm", "jointTorques_B_Nm"]


def _table(times, a, b):
    return np.column_stack([times, np.zeros_like(times), a, b])


def test_assist_is_the_torque_difference_per_joint_and_period():
    t = np.arange(5) * 0.005
    with_device = _table(t, np.array([1.0, 2, 3, 4, 5]), np.array([-10.0, -10, -10, -10, -10]))
    without = _table(t, np.array([31.0, 12, 3, -6, 5]), np.array([-10.0, -9, -8, -7, -6]))
    assist = extract_assist(with_device, without, COLUMNS, ("B", "A"))
    np.testing.assert_array_equal(assist[:, 0], t)
    np.testing.assert_array_equal(assist[:, 1], [0.0, 1, 2, 3, 4])  # B
    np.testing.assert_array_equal(assist[:, 2], [30.0, 10, 0, -10, 0])  # A


def test_steps_sampled_at_other_times_are_refused():
    t = np.arange(4) * 0.005
    ones = np.ones(4)
    with pytest.raises(SimulationError, match="same times"):
        extract_assist(_table(t, ones, ones), _table(t + 0.001, ones, ones), COLUMNS, ("A",))
    with pytest.raises(SimulationError):
        extract_assist(_table(t, ones, ones), _table(t[:3], ones[:3], ones[:3]), COLUMNS, ("A",))


def test_device_force_is_interpolated_linearly_to_the_control_times():
    physics_t = np.arange(11) * 0.001
    truth = np.column_stack([physics_t, 1000.0 * physics_t, np.full(11, -7.0), 2.0 * physics_t])
    columns = ("time_s", "device_tau_A_Nm", "device_tau_B_Nm", "device_state")
    times = np.array([0.0, 0.0025, 0.005, 0.01])
    force = device_force_at(times, truth, columns, ("A", "B"))
    np.testing.assert_allclose(force[:, 1], [0.0, 2.5, 5.0, 10.0])
    np.testing.assert_allclose(force[:, 2], -7.0)
    # Without a device the truth is zero.
    none = device_force_at(times, np.zeros((0, 1)), (), ("A", "B"))
    np.testing.assert_array_equal(none[:, 1:], 0.0)
    np.testing.assert_array_equal(none[:, 0], times)
