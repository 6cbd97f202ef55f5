"""`JointServo`: the HRP-4-like position servo of every joint, run at the physics rate.

Each control period the servo's reference moves linearly from the previous command to the new
one, and its velocity reference is that ramp's slope, as a servo driver interpolates set-points:

    q_ref(t) = q_prev + s (q_cmd − q_prev),  q̇_ref = (q_cmd − q_prev) / T,  s ∈ (0, 1]
    τ = clip(kp (q_ref − q) + kd (q̇_ref − q̇), ±τ_max)

so that tracking a moving reference costs no damping torque (a PD on the absolute velocity would
resist every motion by ``kd q̇``). ``τ`` drives a MuJoCo motor actuator and is what the joint
torque ("current") sensor reports.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import njit
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@njit(cache=True)
def servo_torques(
    previous: FloatArray,
    target: FloatArray,
    velocity_reference: FloatArray,
    fraction: float,
    kp: FloatArray,
    kd: FloatArray,
    limit: FloatArray,
    qpos: FloatArray,
    qvel: FloatArray,
    qpos_index: IntArray,
    dof_index: IntArray,
    out: FloatArray,
    out_index: IntArray,
) -> None:  # pragma: no cover - compiled; covered through JointServo
    """``out[out_index] = clip(kp (q_ref − q) + kd (q̇_ref − q̇), ±τ_max)`` (the module's law).

    Compiled, since it runs every physics step; each element is computed in the order of the
    NumPy expression it replaced, so the torques are the same doubles.
    """
    for i in range(kp.size):
        reference = previous[i] + fraction * (target[i] - previous[i])
        torque = kp[i] * (reference - qpos[qpos_index[i]])
        torque += kd[i] * (velocity_reference[i] - qvel[dof_index[i]])
        out[out_index[i]] = min(max(torque, -limit[i]), limit[i])


@njit(cache=True, inline="always")
def apply_servo(
    servo: tuple[FloatArray, ...],
    indices: tuple[IntArray, ...],
    fraction: float,
    qpos: FloatArray,
    qvel: FloatArray,
    ctrl: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through JointServo
    """`JointServo.apply`: the servo torques at ``fraction`` of the period into ``ctrl``.

    Args:
        servo: ``(previous, target, velocity_reference, kp, kd, limit)``, `JointServo`'s.
        indices: ``(qpos_index, dof_index, actuator_index)``.
        fraction: Where in the control period the step ends [-].
        qpos: ``data.qpos``.
        qvel: ``data.qvel``.
        ctrl: ``data.ctrl``.
    """
    previous, target, velocity_reference, kp, kd, limit = servo
    qpos_index, dof_index, actuator_index = indices
    servo_torques(
        previous,
        target,
        velocity_reference,
        fraction,
        kp,
        kd,
        limit,
        qpos,
        qvel,
        qpos_index,
        dof_index,
        ctrl,
        actuator_index,
    )


class JointServo:
    """PD servos with a velocity reference, saturated at the effort limits.

    Args:
        kp: Proportional gains [N·m/rad].
        kd: Derivative gains [N·m·s/rad].
        effort_limit: Saturation [N·m].
        qpos_index: ``qpos`` address of each joint.
        dof_index: ``qvel`` address of each joint.
        actuator_index: Motor actuator of each joint.
    """

    def __init__(
        self,
        kp: FloatArray,
        kd: FloatArray,
        effort_limit: FloatArray,
        qpos_index: IntArray,
        dof_index: IntArray,
        actuator_index: IntArray,
    ) -> None:
        self.kp, self.kd, self.limit = (
            np.ascontiguousarray(a, float) for a in (kp, kd, effort_limit)
        )
        self.qpos_index, self.dof_index, self.actuator_index = (
            np.ascontiguousarray(a, np.int64) for a in (qpos_index, dof_index, actuator_index)
        )
        self.previous = np.zeros(kp.size)
        self.target = np.zeros(kp.size)
        self.velocity_reference = np.zeros(kp.size)

    def reset(self, positions_rad: FloatArray) -> None:
        """Hold ``positions_rad`` at rest."""
        self.previous = np.array(positions_rad, dtype=float)
        self.target = self.previous.copy()
        self.velocity_reference = np.zeros_like(self.target)

    def set_target(self, positions_rad: FloatArray, period_s: float) -> None:
        """Start a new control period towards ``positions_rad``, reached at its end."""
        self.previous = self.target
        self.target = np.ascontiguousarray(positions_rad, dtype=float)
        self.velocity_reference = (self.target - self.previous) / period_s

    @property
    def law(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """``(previous, target, velocity_reference, kp, kd, limit)``, as `apply_servo` takes them.

        The arrays of the current period (`set_target` replaces the first three).
        """
        return (
            self.previous,
            self.target,
            self.velocity_reference,
            self.kp,
            self.kd,
            self.limit,
        )

    @property
    def indices(self) -> tuple[IntArray, IntArray, IntArray]:
        """``(qpos_index, dof_index, actuator_index)``, as `apply_servo` takes them."""
        return self.qpos_index, self.dof_index, self.actuator_index

    def apply(self, data: mujoco.MjData, fraction: float) -> None:
        """Write the servo torques at ``fraction`` of the control period to the motors."""
        apply_servo(self.law, self.indices, float(fraction), data.qpos, data.qvel, data.ctrl)
