"""`identify_joint_friction`: per-joint friction, armature, offset and noise from a sweep.

On a robot hanging on a stand (fixed base, nothing touching it), each joint's torque reading is
the rigid-body torque of its links (the model's RNEA at the measured ``q, q̇, q̈``) plus what the
model does not have: the rotor's inertia reflected through the gear (armature), the gear's
Coulomb and viscous friction, the reading's constant offset and its noise,

    τ_meas − τ_RNEA(q, q̇, q̈) = I_a q̈ + F_c sgn(q̇) + b q̇ + c + n.

A linear least squares per joint gives ``I_a, F_c, b, c``; the residual's spread is the noise.
The contact estimator's per-joint thresholds (METHOD.md Chapter 3) come from these: a joint's
residual is not a contact unless it exceeds its friction, offset and a few times its noise.
Samples near zero speed are left out, where dry friction is anywhere between ``±F_c``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.signal import savgol_filter

from exobench.errors import ExobenchError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


class CalibrationError(ExobenchError):
    """The sweep does not let a joint's parameters be identified."""


@dataclass(frozen=True)
class JointFriction:
    """What the model lacks at one joint.

    Attributes:
        joint: The joint.
        coulomb_Nm: Coulomb friction ``F_c`` [N·m].
        viscous_Nms_per_rad: Viscous friction ``b`` [N·m·s/rad].
        armature_kgm2: Reflected rotor inertia ``I_a`` [kg·m²].
        offset_Nm: Constant offset of the reading ``c`` [N·m].
        noise_Nm: Standard deviation of what remains [N·m].
        samples: Samples used (moving fast enough).
    """

    joint: str
    coulomb_Nm: float
    viscous_Nms_per_rad: float
    armature_kgm2: float
    offset_Nm: float
    noise_Nm: float
    samples: int

    def threshold_Nm(self, sigmas: float = 4.0) -> float:
        """The residual a contact must exceed at this joint: friction, offset, noise [N·m]."""
        return self.coulomb_Nm + abs(self.offset_Nm) + sigmas * self.noise_Nm

    def as_json(self) -> dict[str, Any]:
        """As ``calibration.json`` holds it."""
        return {**asdict(self), "threshold_Nm": self.threshold_Nm()}


def identify_joint_friction(
    robot: RobotModel,
    times_s: FloatArray,
    positions_rad: FloatArray,
    torques_Nm: FloatArray,
    joints: list[str],
    *,
    min_speed_rad_s: float = 0.05,
    window_s: float = 0.1,
) -> list[JointFriction]:
    """Identify each joint's friction, armature, offset and noise from a fixed-base sweep.

    Args:
        robot: The fixed-base robot model (what the controller knows).
        times_s: (n,) sample times [s], evenly spaced.
        positions_rad: (n x joints) encoder readings, all joints in the model's order [rad].
        torques_Nm: (n x joints) torque readings [N·m].
        joints: The joints to identify (swept ones).
        min_speed_rad_s: Speed below which a sample is left out [rad/s].
        window_s: Length of the Savitzky–Golay window that gives ``q̇`` and ``q̈`` [s].

    Returns:
        One `JointFriction` per joint in ``joints``.

    Raises:
        CalibrationError: If the model has a floating base, or a joint moved too little.
    """
    if not robot.fixed_base:
        raise CalibrationError(
            "friction is identified on a robot on a stand",
            hint="run the calibration with sim.fixed_base: true",
        )
    dt = float(np.median(np.diff(times_s)))
    length = max(round(window_s / dt) | 1, 5)
    # Velocities and accelerations from the encoders alone (a local cubic fit, no lag).
    q = savgol_filter(positions_rad, length, 3, axis=0)
    qd = savgol_filter(positions_rad, length, 3, deriv=1, delta=dt, axis=0)
    qdd = savgol_filter(positions_rad, length, 3, deriv=2, delta=dt, axis=0)
    data = robot.create_data()
    model = robot.pinocchio
    rigid = np.array(
        [pin.rnea(model, data, q[k], qd[k], qdd[k]).copy() for k in range(times_s.size)]
    )
    # The first and last windows are where the derivative filter has no data on one side.
    inner = np.zeros(times_s.size, dtype=bool)
    inner[length : times_s.size - length] = True
    found = []
    for name in joints:
        j = robot.joint_index(name)
        residual = torques_Nm[:, j] - rigid[:, j]
        use = inner & (np.abs(qd[:, j]) > min_speed_rad_s)
        if use.sum() < 50:
            raise CalibrationError(
                f"joint {name} moved too little to identify its friction ({int(use.sum())} "
                "samples above the speed floor)",
                hint="sweep it with a larger amplitude or a longer run",
            )
        basis = np.column_stack(
            [qdd[use, j], np.sign(qd[use, j]), qd[use, j], np.ones(int(use.sum()))]
        )
        solution, *_ = np.linalg.lstsq(basis, residual[use], rcond=None)
        remainder = residual[use] - basis @ solution
        armature, coulomb, viscous, offset = (float(v) for v in solution)
        found.append(
            JointFriction(
                joint=name,
                coulomb_Nm=coulomb,
                viscous_Nms_per_rad=viscous,
                armature_kgm2=armature,
                offset_Nm=offset,
                noise_Nm=float(np.std(remainder)),
                samples=int(use.sum()),
            )
        )
    return found
