"""`attachment_forces`: how hard a worn device pushes where it is declared strapped to the robot.

Where a device's straps and cuffs hold the robot is known to whoever put it on (the device's
fit), and a strapped frame presses through several anchors at once: on its link it exerts a
wrench, not one force. Searched as single forces on the links' surfaces, the back frame's and
the thigh cuffs' contacts leave more unknowns than the loaded rows can pin down (a force and two
surface coordinates each against the base's 6 rows, the waist's 3 and each hip's 3), and their
vertical forces split wrongly between trunk and thighs (docs/contact.md). Declared, they are
few: a force at a cuff's anchor (3 unknowns), a force at a frame's anchors' mean and a moment
(6), so that the joint least squares of the observer's whitened residual

    r = Σ_a (J_a,pᵀ F_a + [J_a,ωᵀ M_a]) + Σ_c J_c,pᵀ F_c,        (METHOD.md 3.1, several contacts)

over the declared attachments ``a`` and the other contacts found ``c`` (at their points) has a
single solution. Only the links and the points are given; the forces come from the residual.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field

from exobench.errors import InvalidParameterError
from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


class DeclaredAttachment(StrictConfig):
    """Where a worn device holds the robot: a link and its anchors there.

    Attributes:
        link: The robot link (its frame's name).
        anchors_m: The anchors in the link's frame [m]: one for a cuff (a force there),
            several for a strapped frame (a force at their mean and a moment: their straps'
            net wrench).
    """

    link: str
    anchors_m: tuple[tuple[float, float, float], ...] = Field(min_length=1)

    @property
    def carries_moment(self) -> bool:
        """Whether it is held through several anchors (a wrench, not one force)."""
        return len(self.anchors_m) > 1


@dataclass(frozen=True)
class AttachmentForce:
    """What one declared attachment exerts on the robot, world axes.

    Attributes:
        link: Its link.
        point_m: Its anchors' mean [m].
        force_N: Its net force [N].
        moment_Nm: Its moment about ``point_m`` (zero for a single anchor) [N·m].
    """

    link: str
    point_m: FloatArray
    force_N: FloatArray
    moment_Nm: FloatArray


@dataclass(frozen=True)
class AttachmentFit:
    """The declared attachments' forces and what the fit explains.

    Attributes:
        forces: Each attachment's force and moment, in the declaration's order.
        explained: The generalized force of the whole fit, the other contacts' forces included
            (the residual's rows, Pinocchio's velocity convention) [N, N·m]; the residual less
            it is what no declared attachment or found contact accounts for.
    """

    forces: list[AttachmentForce]
    explained: FloatArray


def attachment_forces(
    robot: RobotModel,
    data: pin.Data,
    q: FloatArray,
    residual: FloatArray,
    weights: FloatArray,
    attachments: Sequence[DeclaredAttachment],
    others: Sequence[tuple[str, FloatArray]] = (),
) -> AttachmentFit:
    """The declared attachments' forces that, with the other contacts, best explain a residual.

    Args:
        robot: The robot model.
        data: Its data (kinematics and Jacobians are computed at ``q``).
        q: The configuration (the base state's estimate).
        residual: The observer's residual, all rows (Pinocchio's velocity convention).
        weights: Each row's whitening weight (the tracker's: base force, base moment, joints).
        attachments: The declared attachments.
        others: The other contacts found: each one's link and point, world axes [m]; each a
            force there, solved for alongside.

    Returns:
        Each attachment's force and moment, in ``attachments`` order, and the fit's
        generalized force.

    Raises:
        InvalidParameterError: If the residual's or the weights' size is not the model's
            velocity size.
    """
    model = robot.pinocchio
    residual = np.asarray(residual, dtype=float)
    weights = np.asarray(weights, dtype=float)
    if residual.shape != (model.nv,) or weights.shape != (model.nv,):
        raise InvalidParameterError(
            f"the residual and its weights need {model.nv} rows, got {residual.shape} and "
            f"{weights.shape}"
        )
    if not attachments:
        return AttachmentFit([], np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    columns: list[FloatArray] = []
    points: list[FloatArray] = []
    for attachment in attachments:
        point, block = attachment_columns(robot, data, attachment)
        points.append(point)
        columns.append(block)
    for link, point in others:
        columns.append(force_columns(robot, data, link, point))
    unweighted = np.hstack(columns)
    stacked = unweighted * weights[:, None]
    solution = np.asarray(np.linalg.lstsq(stacked, residual * weights, rcond=None)[0], float)
    found, k = [], 0
    for attachment, point in zip(attachments, points, strict=True):
        force = solution[k : k + 3].copy()
        k += 3
        moment = np.zeros(3)
        if attachment.carries_moment:
            moment = solution[k : k + 3].copy()
            k += 3
        found.append(AttachmentForce(attachment.link, point, force, moment))
    return AttachmentFit(found, np.asarray(unweighted @ solution, dtype=float))


def attachment_columns(
    robot: RobotModel, data: pin.Data, attachment: DeclaredAttachment
) -> tuple[FloatArray, FloatArray]:
    """An attachment's anchors' mean (world) [m] and its columns of the fit (nv x 3 or 6).

    ``J_pᵀ`` at the mean for its force, and ``J_ωᵀ`` for its moment where it carries one; the
    kinematics and Jacobians are ``data``'s (``computeJointJacobians``, frame placements).
    """
    frame = robot.frame_id(attachment.link)
    anchors = np.asarray(attachment.anchors_m, dtype=float)
    point = np.asarray(data.oMf[frame].act(np.mean(anchors, axis=0)))
    jacobian = point_jacobian(robot.pinocchio, data, frame, point)
    block = jacobian if attachment.carries_moment else jacobian[:3]
    return point, np.ascontiguousarray(block.T)


def force_columns(robot: RobotModel, data: pin.Data, link: str, point: FloatArray) -> FloatArray:
    """A force's columns of the fit at a point of ``link`` (world axes): ``J_pᵀ`` (nv x 3).

    The kinematics and Jacobians are ``data``'s.
    """
    frame = robot.frame_id(link)
    jacobian = point_jacobian(robot.pinocchio, data, frame, np.asarray(point, dtype=float))
    return np.ascontiguousarray(jacobian[:3].T)


def point_jacobian(model: pin.Model, data: pin.Data, frame: int, point: FloatArray) -> FloatArray:
    """A point's Jacobian: ``v`` to its velocity and to its frame's angular velocity (6 x nv).

    The point is fixed to the frame; both in world axes.
    """
    parent = model.frames[frame].parentJoint
    jacobian = pin.getJointJacobian(model, data, parent, pin.LOCAL_WORLD_ALIGNED)
    lever = point - data.oMi[parent].translation
    shifted = np.array(jacobian, dtype=float)
    # v_p = v_o + ω × (p − o) = v_o − (p − o) × ω.
    shifted[:3] -= np.cross(lever, jacobian[3:].T).T
    return shifted
