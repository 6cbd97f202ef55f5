"""Rigid-body algorithms for controllers and estimators, as ``algorithm(model, data, ...)``.

All quantities use the standard form ``M(q) v̇ + h(q, v) = Sᵀ τ + Σ J_cᵀ f_c + τ_dev`` of
METHOD.md. Jacobians are world-aligned (``LOCAL_WORLD_ALIGNED``): their rows map ``v`` to the
frame origin's linear velocity and the frame's angular velocity, both in world axes.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import RobotModelError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def gravity_torques(model: RobotModel, data: pin.Data, q: FloatArray) -> FloatArray:
    """Generalized gravity ``g(q)`` [N·m, N] (the torques that hold ``q`` at rest)."""
    return np.array(pin.computeGeneralizedGravity(model.pinocchio, data, q))


def inverse_dynamics(
    model: RobotModel, data: pin.Data, q: FloatArray, v: FloatArray, a: FloatArray
) -> FloatArray:
    """Generalized forces ``M(q) a + h(q, v)`` (RNEA, rotor armature included) [N·m, N]."""
    return np.array(pin.rnea(model.pinocchio, data, q, v, a))


def mass_matrix(model: RobotModel, data: pin.Data, q: FloatArray) -> FloatArray:
    """Joint-space inertia matrix ``M(q)`` (symmetric, armature included)."""
    matrix = np.array(pin.crba(model.pinocchio, data, q))
    return np.asarray(np.triu(matrix) + np.triu(matrix, 1).T, dtype=float)


def base_rows(model: RobotModel, generalized: FloatArray) -> FloatArray:
    """The six floating-base rows of a generalized-force vector (force, then moment, base frame).

    These rows carry no motor torque, which is what Chapter 3 uses to detect contacts.

    Raises:
        RobotModelError: If the model has a fixed base.
    """
    if model.fixed_base:
        raise RobotModelError("a fixed-base model has no floating-base rows")
    return np.asarray(generalized[:6], dtype=float)


def joint_rows(model: RobotModel, generalized: FloatArray) -> FloatArray:
    """The actuated-joint rows of a generalized-force vector, in joint order."""
    return np.asarray(generalized[model.base_dofs :], dtype=float)


def center_of_mass(model: RobotModel, data: pin.Data, q: FloatArray) -> FloatArray:
    """Position of the centre of mass in the world [m]."""
    return np.array(pin.centerOfMass(model.pinocchio, data, q))


def center_of_mass_jacobian(model: RobotModel, data: pin.Data, q: FloatArray) -> FloatArray:
    """Jacobian of the centre of mass, world axes (3 x nv)."""
    return np.array(pin.jacobianCenterOfMass(model.pinocchio, data, q))


def frame_placement(model: RobotModel, data: pin.Data, q: FloatArray, frame: str) -> pin.SE3:
    """Placement of a frame (by name or role) in the world."""
    frame_id = model.frame_id(frame)
    pin.framesForwardKinematics(model.pinocchio, data, q)
    return data.oMf[frame_id].copy()


def frame_jacobian(model: RobotModel, data: pin.Data, q: FloatArray, frame: str) -> FloatArray:
    """World-aligned Jacobian of a frame at its origin (6 x nv: linear rows, then angular)."""
    frame_id = model.frame_id(frame)
    return np.array(
        pin.computeFrameJacobian(
            model.pinocchio, data, q, frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
    )
