"""`compute_line_of_action`: the line a contact force acts along (METHOD.md 3.3, corrected).

A pure force ``F`` (world axes) on link ``i`` through a point ``x`` (relative to the link's
origin) gives the generalized force ``τ = J_tᵀ F + J_rᵀ n`` with ``n = x × F`` its moment about
the origin, ``J_t``, ``J_r`` the link's world-aligned Jacobians at its origin. With ``F`` from
the base rows and ``τ`` the observer's residual (all rows: the base's too), the moment is the
least-squares ``n = (J_rᵀ)⁺ (τ − J_tᵀ F)``, and the points with that moment form the line

    x(λ) = (F × n) / |F|² + λ F / |F|

(the thesis's Eqs. 3.6–3.7 are garbled; this is the intended result). The point
``(F × n)/|F|²`` is the line's nearest to the link's origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LineOfAction:
    """A contact force's line, world axes.

    Attributes:
        link: The link it acts on.
        point_m: The line's point nearest the link's origin [m].
        direction: The force's unit direction [-].
        force_N: The force [N].
        moment_Nm: Its moment about the link's origin [N·m].
        unexplained: What of the residual a force on this link cannot explain,
            ``|τ − J_tᵀF − J_rᵀn|`` [N·m, N]: the smaller, the likelier the link.
    """

    link: str
    point_m: FloatArray
    direction: FloatArray
    force_N: FloatArray
    moment_Nm: FloatArray
    unexplained: float = 0.0

    def distance_to(self, point_m: FloatArray) -> float:
        """Distance of a world point from the line [m]."""
        offset = np.asarray(point_m, dtype=float) - self.point_m
        return float(np.linalg.norm(offset - np.dot(offset, self.direction) * self.direction))


def compute_line_of_action(
    robot: RobotModel,
    data: pin.Data,
    q: FloatArray,
    residual: FloatArray,
    force_N: FloatArray,
    link: str,
) -> LineOfAction:
    """The line of action of a force ``force_N`` on ``link`` that explains ``residual``.

    Args:
        robot: The robot model.
        data: Its data (work space).
        q: The configuration (the base state's estimate).
        residual: The observer's residual, all rows (Pinocchio's velocity convention).
        force_N: The contact force, world axes [N] (the base rows').
        link: The touched link.

    Returns:
        The line, world axes.

    Raises:
        InvalidParameterError: If the force is too small to have a direction.
    """
    return compute_lines_of_action(robot, data, q, residual, force_N, (link,))[0]


def compute_lines_of_action(
    robot: RobotModel,
    data: pin.Data,
    q: FloatArray,
    residual: FloatArray,
    force_N: FloatArray,
    links: tuple[str, ...] | list[str],
) -> list[LineOfAction]:
    """`compute_line_of_action` for each of several links, the kinematics evaluated once.

    Raises:
        InvalidParameterError: If the force is too small to have a direction.
    """
    force = np.asarray(force_N, dtype=float)
    magnitude = float(np.linalg.norm(force))
    if magnitude < 1e-6:
        raise InvalidParameterError("a line of action needs a non-zero force")
    model = robot.pinocchio
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frames = [robot.frame_id(link) for link in links]
    # All candidates at once (the estimator tries a dozen links a step): (links x 6 x nv).
    jacobians = np.array(
        [
            pin.getFrameJacobian(model, data, f, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            for f in frames
        ]
    )
    translational, rotational = jacobians[:, :3], jacobians[:, 3:]
    left = np.asarray(residual, dtype=float)[None, :] - np.einsum("kin,i->kn", translational, force)
    # The least-squares moment ``(J_rᵀ)⁺ left`` by its normal equations: every link's ``J_r``
    # holds the floating base's three rotations, so ``J_r J_rᵀ`` is invertible.
    normal = rotational @ np.transpose(rotational, (0, 2, 1))
    moments = np.linalg.solve(normal, np.einsum("kin,kn->ki", rotational, left)[:, :, None])[
        :, :, 0
    ]
    unexplained = np.linalg.norm(left - np.einsum("kin,ki->kn", rotational, moments), axis=1)
    # F × n for every link (numpy.cross costs tens of µs on a dozen 3-vectors).
    f, m = force, moments
    nearest = (
        np.column_stack(
            [
                f[1] * m[:, 2] - f[2] * m[:, 1],
                f[2] * m[:, 0] - f[0] * m[:, 2],
                f[0] * m[:, 1] - f[1] * m[:, 0],
            ]
        )
        / magnitude**2
    )
    direction = force / magnitude
    return [
        LineOfAction(
            link,
            data.oMf[f].translation + nearest[k],
            direction,
            force,
            moments[k],
            float(unexplained[k]),
        )
        for k, (link, f) in enumerate(zip(links, frames, strict=True))
    ]
