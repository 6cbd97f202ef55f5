"""The pneumatic lumbar device's physics step, compiled, and its control-period kernel.

`pneumatic_lumbar_step` is the device's whole law for one physics step: the hinge angles, the
muscles' contraction, moment arm and McKibben tension, the hinge torques, the straps and the
hinge drive (`lumbar_frame_forces`), the robot's share of it in Pinocchio's convention and the
pressure's advance. `PneumaticLumbarDevice.step` calls it from Python (one physics step at a
time); `pneumatic_substeps` calls it inside a whole control period run in machine code with
the servos, MuJoCo (`exobench.sim.native_step`) and the truth rows, as
`exobench.sim.physics_substeps.servo_substeps` does for a robot without a device. Both paths
run the same compiled law, so they compute the same doubles; the tests compare them bit for
bit, and the law against its formulas written again in NumPy.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from exobench.devices.generalized_force import pinocchio_generalized_into
from exobench.devices.mckibben import mckibben_force
from exobench.devices.pressure import pressure_after
from exobench.devices.strap_law import lumbar_frame_forces
from exobench.sim.joint_servo import apply_servo
from exobench.sim.native_step import mj_step1, mj_step2
from exobench.sim.physics_substeps import record_truth_row

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
MPA = 1e6
#: ``(site_xpos, xpos, xmat, cvel, subtree_com, cdof)`` of the MuJoCo data.
DeviceData = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]
#: ``(r, γ, A_x, A_z, L₀, D₀, α₀)``: the muscles' geometry, diameter and braid angle.
MuscleParameters = tuple[float, float, float, float, float, float, float]


@njit(cache=True)
def muscle_contraction_and_moment_arm(
    angle_rad: float, geometry: tuple[float, float, float, float, float]
) -> tuple[float, float]:  # pragma: no cover - compiled; covered through MuscleGeometry
    """A muscle's contraction ``ε(φ)`` [-] and moment arm ``dL/dφ`` [m] (`MuscleGeometry`).

    Args:
        angle_rad: The hinge's flexion ``φ`` [rad].
        geometry: ``(r, γ, A_x, A_z, L₀)``: lever radius [m], lever angle [rad], the upper
            anchor in the hinge plane [m] and the rest length [m].
    """
    r, gamma, anchor_x, anchor_z, rest_length = geometry
    a = angle_rad - gamma
    tip_x, tip_z = -r * math.cos(a), -r * math.sin(a)
    span_x, span_z = anchor_x - tip_x, anchor_z - tip_z
    length = math.hypot(span_x, span_z)
    rate_x, rate_z = r * math.sin(a), -r * math.cos(a)
    return 1.0 - length / rest_length, -(span_x * rate_x + span_z * rate_z) / length


@njit(cache=True)
def pneumatic_lumbar_step(
    device_data: DeviceData,
    qpos: FloatArray,
    qfrc_applied: FloatArray,
    ids: tuple[IntArray, ...],
    gains: FloatArray,
    muscle: MuscleParameters,
    pressure_law: tuple[float, float, float],
    inputs: tuple[float, bool, float, bool, bool],
    free_joint: bool,
    outputs: tuple[FloatArray, ...],
    muscle_state: tuple[FloatArray, ...],
) -> float:  # pragma: no cover - compiled; covered through PneumaticLumbarDevice
    """One physics step of the device (`PneumaticLumbarDevice.step`'s law).

    Args:
        device_data: ``(site_xpos, xpos, xmat, cvel, subtree_com, cdof)`` after ``mj_step1``.
        qpos: ``data.qpos``.
        qfrc_applied: ``data.qfrc_applied``, added to.
        ids: `LumbarFrameMechanism.kernel_ids`.
        gains: The straps' gains this step (`LumbarFrameMechanism.gain_table`).
        muscle: ``(r, γ, A_x, A_z, L₀, D₀, α₀)``: the geometry of
            `muscle_contraction_and_moment_arm`, then diameter [m] and braid angle [rad].
        pressure_law: ``(regulated pressure [Pa], filling τ [s], venting τ [s])``.
        inputs: ``(dt [s], valve open, leak τ [s] or 0, right failed, left failed)``.
        free_joint: Whether the robot's base is a free joint.
        outputs: `LumbarFrameMechanism.kernel_outputs`: the straps' forces, points, wrenches,
            the robot and actuator buffers, the drive's forces, then the robot's total and
            actuator generalized force (Pinocchio).
        muscle_state: Out: ``(pressure acting [Pa], angles, contractions, tensions, torques)``
            (the first a 1-element array).

    Returns:
        The pressure at the step's end [Pa].
    """
    chains, body_rootid, sites, bodies, roots, group_rows, group_bodies = ids[:7]
    drive_bodies, cuff_sites, hinge_dofs, hinge_qpos, dof_index = ids[7:]
    forces, points, wrenches, robot_qfrc, actuator_qfrc, drive, robot_tau, actuator_tau = outputs
    acting, angles, contractions, tensions, torques = muscle_state
    dt_s, valve_open, leak_s, right_failed, left_failed = inputs
    pressure = acting[0]
    for i in range(hinge_qpos.size):
        angles[i] = qpos[hinge_qpos[i]]
        geometry = (muscle[0], muscle[1], muscle[2], muscle[3], muscle[4])
        epsilon, moment_arm = muscle_contraction_and_moment_arm(angles[i], geometry)
        contractions[i] = epsilon
        failed = right_failed if i == 0 else left_failed
        force = 0.0 if failed else mckibben_force(pressure, epsilon, muscle[5], muscle[6])
        tensions[i] = force
        torques[i] = -force * moment_arm
    lumbar_frame_forces(
        device_data,
        qfrc_applied,
        chains,
        body_rootid,
        sites,
        bodies,
        roots,
        gains,
        group_rows,
        group_bodies,
        drive_bodies,
        cuff_sites,
        hinge_dofs,
        torques,
        (forces, points, wrenches, robot_qfrc, actuator_qfrc, drive),
    )
    pinocchio_generalized_into(robot_qfrc, qpos, free_joint, dof_index, robot_tau)
    pinocchio_generalized_into(actuator_qfrc, qpos, free_joint, dof_index, actuator_tau)
    # The pressure acting during this step was the one at its start; advance it for the next.
    target = pressure_law[0] if valve_open else 0.0
    return pressure_after(pressure, target, (pressure_law[1], pressure_law[2]), dt_s, leak_s)


@njit(cache=True)
def _device_truth_row(
    row: FloatArray,
    time_s: float,
    valve_open: bool,
    outputs: tuple[FloatArray, ...],
    muscle_state: tuple[FloatArray, ...],
) -> None:  # pragma: no cover - compiled; covered through PneumaticLumbarDevice
    """``[time, *PneumaticLumbarDevice.truth_row()]`` into ``row``."""
    forces, robot_tau, actuator_tau = outputs[0], outputs[6], outputs[7]
    acting, angles, contractions, tensions, torques = muscle_state
    row[0] = time_s
    k = 1
    for values in (robot_tau, actuator_tau):
        for i in range(values.size):
            row[k] = values[i]
            k += 1
    row[k] = 1.0 if valve_open else 0.0
    row[k + 1] = acting[0] / MPA
    k += 2
    for i in range(angles.size):
        row[k] = angles[i]
        row[k + 1] = contractions[i]
        row[k + 2] = tensions[i]
        row[k + 3] = -torques[i]
        k += 4
    for s in range(forces.shape[0]):
        for a in range(3):
            row[k] = forces[s, a]
            k += 1


@njit(cache=True)
def pneumatic_substeps(
    model: int,
    data: int,
    clock: tuple[int, bool, float, float],
    pressure_Pa: float,
    servo: tuple[FloatArray, ...],
    indices: tuple[IntArray, ...],
    state: tuple[FloatArray, ...],
    truth: tuple[FloatArray, int, bool, int, IntArray],
    derived: tuple[FloatArray, ...],
    device: tuple[DeviceData, tuple[IntArray, ...], MuscleParameters],
    pressure_law: tuple[float, float, float],
    step_inputs: tuple[FloatArray, BoolArray, FloatArray, BoolArray],
    outputs: tuple[FloatArray, ...],
    muscle_state: tuple[FloatArray, ...],
    device_rows: FloatArray,
) -> tuple[float, float]:  # pragma: no cover - compiled; covered through MujocoPlant
    """Integrate one control period of the robot wearing the pneumatic device.

    Each step, as `MujocoPlant._physics_step` does: the servo torques, ``mj_step1`` (skipped on
    the first step when a reading's ``mj_forward`` evaluated the state), the device's forces
    (`pneumatic_lumbar_step`) in a cleared ``qfrc_applied``, ``mj_step2``; then the truth row
    and the device's truth row of the state the step started from.

    Args:
        model: ``MjModel._address``.
        data: ``MjData._address``.
        clock: See `PeriodArguments`.
        pressure_Pa: The muscles' pressure now [Pa].
        servo: See `apply_servo`.
        indices: See `apply_servo`.
        state: See `PeriodArguments`.
        truth: See `PeriodArguments`.
        derived: See `record_truth_row`.
        device: ``(device data, ids, muscle)`` of `pneumatic_lumbar_step`.
        pressure_law: See `pneumatic_lumbar_step`.
        step_inputs: Per step: the straps' gains ``(substeps, straps, 4)``, the valve, the
            leak's τ (0: none) and each side's failure ``(substeps, 2)``.
        outputs: See `pneumatic_lumbar_step`.
        muscle_state: See `pneumatic_lumbar_step`: the last step's at the end.
        device_rows: The device log's rows of this period (`RowLog.reserve`).

    Returns:
        ``data.time`` at the end [s], as MuJoCo advances it, and the pressure then [Pa].
    """
    substeps, evaluated, time_s, timestep_s = clock
    qpos, qvel, ctrl, qfrc_applied = state[0], state[1], state[2], state[3]
    buffer, first_row, free_joint, root, plates = truth
    device_data, ids, muscle = device
    gains, valve, leak, failed = step_inputs
    base = np.empty(7)
    for k in range(substeps):
        if free_joint:
            base[:] = qpos[:7]
        apply_servo(servo, indices, (k + 1) / substeps, qpos, qvel, ctrl)
        if not evaluated:
            mj_step1(model, data)
        evaluated = False
        qfrc_applied[:] = 0.0
        muscle_state[0][0] = pressure_Pa
        pressure_Pa = pneumatic_lumbar_step(
            device_data,
            qpos,
            qfrc_applied,
            ids,
            gains[k],
            muscle,
            pressure_law,
            (timestep_s, valve[k], leak[k], failed[k, 0], failed[k, 1]),
            free_joint,
            outputs,
            muscle_state,
        )
        mj_step2(model, data)
        time_s = time_s + timestep_s
        if first_row >= 0:
            record_truth_row(
                buffer[first_row + k], time_s - timestep_s, base, free_joint, root, plates, derived
            )
            _device_truth_row(device_rows[k], time_s - timestep_s, valve[k], outputs, muscle_state)
    return time_s, pressure_Pa
