"""`ContactLinkSearch`: which link is touched, from the joints' external torques (METHOD.md 3.2).

A force on a link loads the joints between it and the base and none beyond it. Searching the
kinematic tree from the base (depth first), the touched link is the child of the most distal
joint whose external torque exceeds its threshold; with several contacts, each most distal
exceeding joint of its own branch (a joint none of whose descendants exceed) names one.

The thresholds are per joint, calibrated from a contact-free run (`calibrate_joint_thresholds`):
each joint's largest residual there, which holds its noise, its friction and the model's error,
times a margin. One threshold for all (the thesis's) is set by the noisiest joint and hides
a small torque at a quiet one: an elbow's, where the force's lever is short, moving the blame
to the shoulder.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def calibrate_joint_thresholds(
    joint_residuals: FloatArray,
    margin: float = 1.5,
    floor_Nm: float = 0.15,
    friction_Nm: FloatArray | None = None,
) -> FloatArray:
    """Per-joint thresholds from the residuals of a contact-free run and the joints' friction.

    A joint's Coulomb friction holds up to ``F_c`` of any torque without a motion, and a quiet
    contact-free stance does not show it (the friction there carries nothing); when the robot
    is touched and sways, it does. So each threshold is at least the joint's friction plus the
    floor.

    Args:
        joint_residuals: (readings x joints) the observer's joint rows while nothing touches
            the robot [N·m].
        margin: Factor on each joint's largest residual [-].
        floor_Nm: Least threshold [N·m]: a quiet stance has almost no residual to measure,
            and the body's sway when it is touched loads distant joints by up to 0.1 N·m.
        friction_Nm: Each joint's Coulomb friction [N·m] (`exobench calibrate`'s); None: none.

    Returns:
        One threshold per joint [N·m].

    Raises:
        InvalidParameterError: If there are no readings or they are not finite.
    """
    residuals = np.asarray(joint_residuals, dtype=float)
    if residuals.ndim != 2 or residuals.shape[0] == 0 or not np.all(np.isfinite(residuals)):
        raise InvalidParameterError(
            "the contact-free run gives no finite residuals to calibrate the thresholds from"
        )
    friction = np.zeros(residuals.shape[1]) if friction_Nm is None else np.asarray(friction_Nm)
    if friction.shape != (residuals.shape[1],) or not np.all(np.isfinite(friction)):
        raise InvalidParameterError(
            f"the joints' friction must be {residuals.shape[1]} finite values [N·m]"
        )
    return np.asarray(
        np.maximum(margin * np.max(np.abs(residuals), axis=0), floor_Nm + np.abs(friction))
    )


class ContactLinkSearch:
    """The touched links from the joints' external torques.

    Args:
        robot: The robot model.
        thresholds_Nm: One threshold per joint of ``robot.joint_names`` [N·m].
    """

    def __init__(self, robot: RobotModel, thresholds_Nm: FloatArray) -> None:
        thresholds = np.asarray(thresholds_Nm, dtype=float)
        if thresholds.shape != (robot.n_joints,) or np.any(thresholds <= 0):
            raise InvalidParameterError(
                f"the contact search needs {robot.n_joints} positive thresholds [N·m]"
            )
        self.robot = robot
        self.thresholds_Nm = thresholds
        model = robot.pinocchio
        self._ids = [int(model.getJointId(name)) for name in robot.joint_names]
        # Each joint's descendants among the robot's joints, and the link it carries.
        position = {joint: k for k, joint in enumerate(self._ids)}
        self._descendants = [
            [position[d] for d in model.subtrees[joint] if d != joint and d in position]
            for joint in self._ids
        ]
        self._links = [self._link_of(model, joint) for joint in self._ids]
        self._below: dict[str, tuple[str, ...]] = {}
        self.root_link = self._link_of(model, 1)
        """The floating base's link: touched when the base sees a force and no joint does."""

    @staticmethod
    def _link_of(model: pin.Model, joint: int) -> str:
        for frame in model.frames:
            if frame.parentJoint == joint and frame.type == pin.FrameType.BODY:
                return str(frame.name)
        return str(model.names[joint])

    def child_links(self, link: str) -> tuple[str, ...]:
        """The links below ``link`` in the tree (the root link's: all the others)."""
        if link not in self._below:
            self._below[link] = self._links_below(link)
        return self._below[link]

    def _links_below(self, link: str) -> tuple[str, ...]:
        model = self.robot.pinocchio
        parent = 1 if link == self.root_link else None
        for joint, name in zip(self._ids, self._links, strict=True):
            if name == link:
                parent = joint
        if parent is None:
            return ()
        return tuple(
            name
            for joint, name in zip(self._ids, self._links, strict=True)
            if joint != parent and parent in model.supports[joint]
        )

    def exceeding(self, joint_torques_Nm: FloatArray) -> NDArray[np.bool_]:
        """Which joints' external torques exceed their thresholds."""
        return np.asarray(np.abs(joint_torques_Nm) > self.thresholds_Nm)

    def find(self, joint_torques_Nm: FloatArray) -> tuple[str, ...]:
        """The touched links, in depth-first order from the base (empty: none found).

        Args:
            joint_torques_Nm: The observer's joint rows, ``robot.joint_names`` order [N·m].
        """
        over = self.exceeding(np.asarray(joint_torques_Nm, dtype=float))
        return tuple(
            self._links[k]
            for k in range(len(self._ids))
            if over[k] and not any(over[d] for d in self._descendants[k])
        )
