"""`StaticTorqueLimit`: a Pink limit that keeps the torque holding each posture within the motors'.

A posture the robot's motors cannot hold is as infeasible as one beyond the joint limits: the
evaluation's replay (METHOD.md Chapter 6, step 2) holds every posture of the motion with the
robot's own motors, the device off. The torque that holds a posture at rest is the generalized
gravity ``g(q)``; on a robot standing on its soles only the rows of the joints that no contact
enters (the waist, the chest, the neck, the arms: no sole below them) are known without the split
of the weight between the feet, and those are the rows a bent lift loads (the waist). With
``∂g/∂q`` from Pinocchio's analytic derivatives, a displacement ``Δq`` keeps them within a share
``r`` of the effort limits ``τ_max`` when

    ± ∂g/∂q Δq ≤ gain (r τ_max ∓ g),

(``|g + ∂g/∂q Δq| ≤ r τ_max`` to first order, approached no faster than ``gain``, the share of
the remaining room one step may take), the same form as Pink's configuration limit.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pink.configuration import Configuration
from pink.limits import Limit

from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def contact_free_joints(robot: RobotModel) -> list[str]:
    """The actuated joints with no sole below them (their static torque needs no contact model)."""
    model = robot.pinocchio
    sole_joints = {
        model.frames[robot.frame_id(sole.frame)].parentJoint for sole in robot.soles.values()
    }
    free = []
    for name in robot.joint_names:
        joint_id = model.getJointId(name)
        if not sole_joints.intersection(model.subtrees[joint_id]):
            free.append(name)
    return free


class StaticTorqueLimit(Limit):  # type: ignore[misc]  # pink is untyped here
    """The static torques of the contact-free joints kept within ``ratio`` of their effort limits.

    Args:
        robot: The robot model (loads and device as point masses).
        ratio: Share of each effort limit the posture may take (the rest is left to the motion's
            dynamics and to the tracker's feedback) [-].
        gain: Share of the remaining room one step may use [-].
    """

    def __init__(self, robot: RobotModel, ratio: float, gain: float = 0.5) -> None:
        self.joints = contact_free_joints(robot)
        self.rows = [robot.base_dofs + robot.joint_index(j) for j in self.joints]
        effort = robot.joint_effort_limits()
        self.bound_Nm = ratio * effort[[robot.joint_index(j) for j in self.joints]]
        self.gain = gain

    def compute_qp_inequalities(
        self, configuration: Configuration, dt: float
    ) -> tuple[FloatArray, FloatArray]:
        """``(G, h)`` of ``G Δq ≤ h`` (the displacement ``Δq`` in the tangent space)."""
        model, data = configuration.model, configuration.data
        torque = np.asarray(pin.computeGeneralizedGravity(model, data, configuration.q))[self.rows]
        derivative = np.asarray(
            pin.computeGeneralizedGravityDerivatives(model, data, configuration.q)
        )[self.rows]
        # Where a posture already exceeds the bound (the settling start), the room is negative
        # and the step must bring it back; the QP may then be infeasible, and the caller drops
        # this limit for that step like the other soft ones.
        g = np.vstack([derivative, -derivative])
        h = self.gain * np.concatenate([self.bound_Nm - torque, self.bound_Nm + torque])
        return g, h
