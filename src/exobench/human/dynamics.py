"""The L5/S1 extension moment by inverse dynamics (METHOD.md Chapter 2, Eq. 2.2).

Top-down: Pinocchio's recursive Newton–Euler algorithm runs from the leaves to the root, so the
torque it returns at the lumbar joint depends only on what lies above L5/S1 (trunk, head, arms,
the load in the hands and a device carried by the trunk): `τ_dyn = M θ̈ + C + G` of that subtree.
Bottom-up: the same joint seen from the feet, with the measured ground reaction: the wrench the
whole body would need at its root minus the one the force plates supply is the residual, and the
bottom-up L5/S1 wrench is the top-down one minus that residual carried to L5/S1. Where the
model, the motion and the plates were perfect, the two agree.

The extension moment is positive when it extends the trunk: it is the negative of the lumbar
flexion torque (flexion is the coordinate's positive direction).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.human.body import LUMBAR_FLEXION, HumanModel
from exobench.human.kinematics_filter import JointKinematics


@dataclass(frozen=True)
class GroundWrench:
    """The ground reaction on the body, at the laboratory origin, laboratory axes.

    Attributes:
        force_N: (frames x 3) force [N].
        moment_Nm: (frames x 3) moment about the origin [N·m].
    """

    force_N: NDArray[np.float64]
    moment_Nm: NDArray[np.float64]

    @staticmethod
    def from_center_of_pressure(
        force_N: NDArray[np.float64],
        cop_m: NDArray[np.float64],
        free_moment_Nm: NDArray[np.float64],
    ) -> GroundWrench:
        """From force, centre of pressure and free moment (as force plates report them)."""
        cop = np.nan_to_num(cop_m)
        return GroundWrench(force_N, np.cross(cop, force_N) + np.nan_to_num(free_moment_Nm))


def lumbar_moment_top_down(human: HumanModel, kinematics: JointKinematics) -> NDArray[np.float64]:
    """(frames,) L5/S1 extension moment from the motion of the body above it [N·m]."""
    model = human.model
    data = model.createData()
    index = human.coordinate_index(LUMBAR_FLEXION)
    moments = np.empty(len(kinematics.times_s))
    for frame, (q, v, a) in enumerate(zip(kinematics.q, kinematics.v, kinematics.a, strict=True)):
        moments[frame] = -pin.rnea(model, data, q, v, a)[index]
    return moments


def root_wrench_world(human: HumanModel, kinematics: JointKinematics) -> GroundWrench:
    """The wrench the whole body needs from outside: `Σ (ṗ, L̇)` minus gravity, at the origin.

    This is what the ground must supply when nothing else touches the body (it is what force
    plates under both feet measure). The synthetic subject uses it to make its plate data.
    """
    model = human.model
    data = model.createData()
    root = human.segments["pelvis"]
    forces, moments = [], []
    for q, v, a in zip(kinematics.q, kinematics.v, kinematics.a, strict=True):
        pin.rnea(model, data, q, v, a)
        world = data.oMi[root].act(data.f[root])
        forces.append(world.linear.copy())
        moments.append(world.angular.copy())
    return GroundWrench(np.array(forces), np.array(moments))


def lumbar_moment_bottom_up(
    human: HumanModel, kinematics: JointKinematics, ground: GroundWrench
) -> NDArray[np.float64]:
    """(frames,) L5/S1 extension moment from the ground reaction and the legs' motion [N·m]."""
    model = human.model
    data = model.createData()
    root = human.segments["pelvis"]
    lumbar_joint = human.model.getJointId(LUMBAR_FLEXION)
    axis = np.array([0.0, 1.0, 0.0])  # the lumbar flexion axis, as build_human_model sets it
    moments = np.empty(len(kinematics.times_s))
    for frame, (q, v, a) in enumerate(zip(kinematics.q, kinematics.v, kinematics.a, strict=True)):
        pin.rnea(model, data, q, v, a)
        measured = pin.Force(ground.force_N[frame], ground.moment_Nm[frame])
        residual_world = data.oMi[root].act(data.f[root]) - measured
        residual_lumbar = data.oMi[lumbar_joint].actInv(residual_world)
        wrench = data.f[lumbar_joint] - residual_lumbar
        moments[frame] = -float(axis @ wrench.angular)
    return moments
