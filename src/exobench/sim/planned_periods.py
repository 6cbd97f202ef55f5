"""Many control periods of planned servo targets in one compiled call, a reading after each.

When the commands are known before the run (a playback: each depends on the time alone),
`MujocoPlant.play` need not return to Python between periods. `planned_periods` does, for
each period, what `MujocoPlant.command` and the clean half of `MujocoPlant.read` do: the
servo's new ramp (`JointServo.set_target`), the period's physics steps (`servo_substeps`),
``mj_forward`` and a copy of the sensor block. The arithmetic is the same and in the same
order, so the states, the truth rows and the readings are the same doubles; the plant's tests
compare the two runs bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from exobench.sim.native_step import mj_forward
from exobench.sim.physics_substeps import servo_substeps

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@njit(cache=True)
def planned_periods(
    model: int,
    data: int,
    clock: tuple[int, bool, float, float],
    period_s: float,
    targets: FloatArray,
    servo: tuple[FloatArray, ...],
    indices: tuple[IntArray, ...],
    state: tuple[FloatArray, ...],
    truth: tuple[FloatArray, int, bool, int, IntArray],
    derived: tuple[FloatArray, ...],
    sensordata: FloatArray,
    readings: FloatArray,
    times: FloatArray,
) -> int:  # pragma: no cover - compiled; covered through MujocoPlant.play
    """Run one control period per row of ``targets``, stopping at the first that diverges.

    Args:
        model: ``MjModel._address``.
        data: ``MjData._address``.
        clock: ``(substeps, evaluated, data.time [s], timestep [s])`` (`PeriodArguments`).
        period_s: The control period [s].
        targets: (periods x joints) servo targets, one row per period [rad].
        servo: `JointServo.law`; its first three arrays are updated in place, period by period,
            as `JointServo.set_target` replaces them.
        indices: See `apply_servo`.
        state: ``(qpos, qvel, ctrl, qfrc_applied)`` of the data.
        truth: ``(buffer, first row or -1 for none, free joint, root body, sole plates)``: the
            periods' rows follow each other from the first.
        derived: See `record_truth_row`.
        sensordata: ``data.sensordata``.
        readings: (periods x sensors) the sensor block after each period (filled).
        times: (periods,) ``data.time`` after each period [s] (filled).

    Returns:
        The periods run: all of them, or up to and including the first after which a
        coordinate is not finite.
    """
    substeps, evaluated, time_s, timestep_s = clock
    previous, target, velocity_reference = servo[0], servo[1], servo[2]
    buffer, first_row, free_joint, root, plates = truth
    qpos = state[0]
    for k in range(targets.shape[0]):
        # `JointServo.set_target`: the ramp from the last target to this one, and its slope.
        for i in range(target.size):
            previous[i] = target[i]
            target[i] = targets[k, i]
            velocity_reference[i] = (target[i] - previous[i]) / period_s
        row = first_row + k * substeps if first_row >= 0 else -1
        time_s = servo_substeps(
            model,
            data,
            (substeps, evaluated, time_s, timestep_s),
            servo,
            indices,
            state,
            (buffer, row, free_joint, root, plates),
            derived,
        )
        # What `MujocoPlant.command` ends with: the reading's evaluation at the state reached.
        mj_forward(model, data)
        evaluated = True
        readings[k, :] = sensordata
        times[k] = time_s
        total = 0.0
        for value in qpos:
            total += value
        if not math.isfinite(total):
            return k + 1
    return int(targets.shape[0])
