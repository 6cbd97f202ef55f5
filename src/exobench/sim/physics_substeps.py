"""One control period's physics steps in machine code: servos, MuJoCo, ground truth.

`MujocoPlant.command` integrates a control period as ``substeps`` physics steps. Per step it
sets the servo torques (`servo_torques`), steps MuJoCo and logs a ground-truth row; in Python
those calls cost more than the physics itself. `servo_substeps` runs the whole period in one
compiled call, calling ``libmujoco`` directly (`native_step`). It does what the Python loop
does, in the same order and with the same arithmetic, so the simulation and its truth are the
same doubles; the plant's tests compare the two bit for bit.

A device's own kernel (`exobench.devices`) reuses `apply_servo` (`joint_servo`),
`record_truth_row` and the step functions between its ``mj_step1`` and ``mj_step2``.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit
from numpy.typing import NDArray

from exobench.sim.joint_servo import apply_servo
from exobench.sim.native_step import mj_step, mj_step2

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@njit(cache=True, inline="always")
def record_truth_row(
    row: FloatArray,
    time_s: float,
    base: FloatArray,
    free_joint: bool,
    root: int,
    plates: IntArray,
    derived: tuple[FloatArray, ...],
) -> None:  # pragma: no cover - compiled; covered through MujocoPlant
    """`GroundTruthLog.record` into ``row``, from the state the step started from.

    Args:
        row: The row to fill (`TRUTH_COLUMNS`).
        time_s: Time of the state the step started from [s].
        base: ``qpos[:7]`` of that state (free joint only).
        free_joint: Whether the base pose is ``qpos[:7]``.
        root: The robot's root body.
        plates: The right and the left sole plate's body.
        derived: ``(xpos, xquat, subtree_com, cfrc_ext)`` as ``mj_step`` leaves them.
    """
    xpos, xquat, subtree_com, cfrc_ext = derived
    row[0] = time_s
    if free_joint:
        row[1:8] = base
    else:
        row[1:4] = xpos[root]
        row[4:8] = xquat[root]
    row[8:11] = subtree_com[root]
    row[11:14] = cfrc_ext[plates[0], 3:]
    row[14:17] = cfrc_ext[plates[1], 3:]


class PeriodArguments(NamedTuple):
    """What a compiled control period needs of the plant, grouped as the kernels take it.

    A named tuple, not a dataclass: one is built every control period, at a third of the cost.

    Attributes:
        data: The MuJoCo data (for a device's own views of it).
        pointers: ``(MjModel._address, MjData._address)``.
        clock: ``(substeps, evaluated, data.time [s], timestep [s])``: ``evaluated`` says that
            a reading's ``mj_forward`` ran on the current state.
        servo: `JointServo`'s ``(previous, target, velocity_reference, kp, kd, limit)``.
        indices: ``(qpos_index, dof_index, actuator_index)``.
        state: ``(qpos, qvel, ctrl, qfrc_applied)`` of ``data``.
        truth: ``(buffer, first row or -1 for none, free joint, root body, sole plates)``.
        derived: ``(xpos, xquat, subtree_com, cfrc_ext)`` of ``data``.
    """

    data: mujoco.MjData
    pointers: tuple[int, int]
    clock: tuple[int, bool, float, float]
    servo: tuple[FloatArray, ...]
    indices: tuple[IntArray, ...]
    state: tuple[FloatArray, ...]
    truth: tuple[FloatArray, int, bool, int, IntArray]
    derived: tuple[FloatArray, ...]


@njit(cache=True)
def servo_substeps(
    model: int,
    data: int,
    clock: tuple[int, bool, float, float],
    servo: tuple[FloatArray, ...],
    indices: tuple[IntArray, ...],
    state: tuple[FloatArray, ...],
    truth: tuple[FloatArray, int, bool, int, IntArray],
    derived: tuple[FloatArray, ...],
) -> float:  # pragma: no cover - compiled; covered through MujocoPlant
    """Integrate one control period of a robot that wears no device.

    Each step: the servo torques at ``(k + 1) / substeps`` of the period, then ``mj_step``, or
    only ``mj_step2`` on the first step when a reading's ``mj_forward`` evaluated the state
    already (see `MujocoPlant._physics_step`), then a truth row of the state it started from.

    Args:
        model: ``MjModel._address``.
        data: ``MjData._address``.
        clock: See `PeriodArguments`.
        servo: See `apply_servo`.
        indices: See `apply_servo`.
        state: See `PeriodArguments`.
        truth: See `PeriodArguments`; the buffer is the truth log's (`RowLog.reserve`).
        derived: See `record_truth_row`.

    Returns:
        ``data.time`` at the end [s], as MuJoCo advances it (``time += timestep``).
    """
    substeps, evaluated, time_s, timestep_s = clock
    qpos, qvel, ctrl = state[0], state[1], state[2]
    buffer, first_row, free_joint, root, plates = truth
    base = np.empty(7)
    for k in range(substeps):
        if free_joint:
            base[:] = qpos[:7]
        apply_servo(servo, indices, (k + 1) / substeps, qpos, qvel, ctrl)
        if evaluated:
            mj_step2(model, data)
            evaluated = False
        else:
            mj_step(model, data)
        time_s = time_s + timestep_s
        if first_row >= 0:
            record_truth_row(
                buffer[first_row + k], time_s - timestep_s, base, free_joint, root, plates, derived
            )
    return time_s
