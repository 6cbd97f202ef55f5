"""`JointDrives`: what each joint's drive adds to the rigid-body model, as the robot knows it.

A geared motor reflects its rotor's inertia through the gear (the armature ``I_a``, on the
joint's diagonal of the mass matrix), and its gear loses torque to viscous friction ``b q̇``
before the link receives it; the torque "sensor" of a robot without torque sensors reads the
motor's torque (`exobench.sim.torque_sensing`). Both are on a drive's data sheet and are
identified by a calibration sweep (`exobench.estimation.joint_calibration`). A contact observer
without them reads ``I_a q̈ + b q̇`` as a contact on every moving joint: 0.1 kg·m² at 3 rad/s²
and 0.5 N·m·s/rad at 1 rad/s are 0.3 and 0.5 N·m, above the link search's thresholds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class JointDrives:
    """Each joint's reflected rotor inertia and viscous friction, robot joint order.

    Attributes:
        armature_kgm2: Reflected rotor inertia ``I_a`` per joint [kg·m²].
        viscous_Nms_per_rad: Viscous friction ``b`` per joint [N·m·s/rad].
    """

    armature_kgm2: FloatArray
    viscous_Nms_per_rad: FloatArray

    def __post_init__(self) -> None:
        armature = np.asarray(self.armature_kgm2, dtype=float)
        viscous = np.asarray(self.viscous_Nms_per_rad, dtype=float)
        if armature.ndim != 1 or armature.shape != viscous.shape:
            raise InvalidParameterError(
                f"joint drives need one armature and one viscous friction per joint, got "
                f"shapes {armature.shape} and {viscous.shape}"
            )
        if not (np.all(np.isfinite(armature)) and np.all(np.isfinite(viscous))):
            raise InvalidParameterError(
                "joint drives' armature and viscous friction must be finite"
            )
        if np.any(armature < 0) or np.any(viscous < 0):
            raise InvalidParameterError(
                "joint drives' armature and viscous friction must not be negative"
            )
        object.__setattr__(self, "armature_kgm2", armature)
        object.__setattr__(self, "viscous_Nms_per_rad", viscous)

    @classmethod
    def none(cls, joints: int) -> JointDrives:
        """Drives that add nothing: the rigid-body model alone."""
        return cls(np.zeros(joints), np.zeros(joints))
