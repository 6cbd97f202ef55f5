"""Step 3 of the protocol (METHOD.md Chapter 6.3): assist = torque without − torque with.

Both steps are sampled at the same control periods, so the subtraction needs no resampling; the
device's true generalized force (logged every physics step) is brought to those times to judge it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from exobench.errors import SimulationError

FloatArray = NDArray[np.float64]


def extract_assist(
    with_device: FloatArray,
    without_device: FloatArray,
    columns: Sequence[str],
    joint_names: Sequence[str],
) -> FloatArray:
    """The assist torque of every joint at every control period.

    Args:
        with_device: Step-1 sensor table (rows: control periods; ``columns``).
        without_device: Step-2 sensor table, the same periods.
        columns: Their column names (``time_s``, ``jointTorques_<joint>_Nm``, ...).
        joint_names: The joints, in output order.

    Returns:
        Time [s] and the assist of each joint [N·m]: ``(rows, 1 + joints)``.

    Raises:
        SimulationError: If the two tables do not cover the same control periods.
    """
    if with_device.shape != without_device.shape or not np.array_equal(
        with_device[:, 0], without_device[:, 0]
    ):
        raise SimulationError(
            "steps 1 and 2 were not sampled at the same times: "
            f"{with_device.shape} vs {without_device.shape} rows x columns"
        )
    torques = [list(columns).index(f"jointTorques_{n}_Nm") for n in joint_names]
    assist = without_device[:, torques] - with_device[:, torques]
    return np.column_stack([with_device[:, 0], assist])


def device_force_at(
    times_s: FloatArray,
    device_truth: FloatArray,
    device_columns: Sequence[str],
    joint_names: Sequence[str],
) -> FloatArray:
    """The device's true generalized force on each joint at ``times_s`` (linear in time).

    Args:
        times_s: Where to evaluate [s].
        device_truth: The device's truth table, every physics step (time first); empty or None
            rows for no device give zeros.
        device_columns: Its columns (``device_tau_<joint>_Nm``).
        joint_names: The joints, in output order.

    Returns:
        Time [s] and the device's force on each joint [N·m]: ``(times, 1 + joints)``.
    """
    if device_truth.size == 0:
        return np.column_stack([times_s, np.zeros((times_s.size, len(joint_names)))])
    wanted = [list(device_columns).index(f"device_tau_{n}_Nm") for n in joint_names]
    at_times = [np.interp(times_s, device_truth[:, 0], device_truth[:, c]) for c in wanted]
    return np.column_stack([times_s, *at_times])
