"""`compute_line_of_action`: the line a contact force acts along (METHOD.md 3.3, corrected).

A pure force ``F`` (world axes) on link ``i`` through a point ``x`` (relative to the link's
origin) gives the generalized force ``τ = J_tᵀ F + J_rᵀ n`` with ``n = x × F`` its moment about
the origin, ``J_t``, ``J_r`` the link's world-aligned Jacobians at its origin. With ``F`` from
the base rows and ``τ`` the observer's residual (all rows: the base's too), the moment is the
least-squares ``n = (J_rᵀ)⁺ (τ − J_tᵀ F)``, and the points with that moment form the line

    x(λ) = (F × n) / |F|² + λ F / |F|

(the thesis's Eqs. 3.6–3.7 are garbled; this is the intended result). The point
``(F × n)/|F|²`` is the line's nearest to the link's origin.

The estimator tries a dozen candidate links every reading: their lines come from one pass of the
kinematics and one compiled loop (`lines_of_action_kernel`), 44 µs for ten links where a
frame Jacobian and a NumPy solve per link took 160 µs (this 2-core machine).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numba import njit
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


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


@njit(cache=True)
def lines_of_action_kernel(
    jacobian: FloatArray,
    carrying: FloatArray,
    joints: IntArray,
    residual: FloatArray,
    force: FloatArray,
    origins: FloatArray,
    points: FloatArray,
    moments: FloatArray,
    unexplained: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through compute_lines_of_action
    """The line of action of ``force`` on each of several links, in machine code.

    With the world's origin as the reference point one product ``J_tᵀF`` serves every link
    (the line does not depend on the point): link ``k``'s moment about the origin is the
    least-squares ``n₀ = (J_rᵀ)⁺ (τ − J_tᵀF)`` over its carrying joints' columns, by the normal
    equations (every link's ``J_r`` holds the floating base's three rotations, so ``J_r J_rᵀ``
    is invertible), and about its own origin ``p`` it is ``n = n₀ − p × F``.

    Args:
        jacobian: (6 x nv) every joint's motion, world axes at the world's origin
            (Pinocchio's ``data.J``).
        carrying: (njoints x nv) 1 where a column moves a joint's body
            (`RobotModel.carrying_columns`).
        joints: Each link's joint.
        residual: The observer's residual, all rows.
        force: The force, world axes [N].
        origins: (links x 3) each link's origin, world [m].
        points: Out: (links x 3) each line's point nearest its link's origin [m].
        moments: Out: (links x 3) the force's moment about each link's origin [N·m].
        unexplained: Out: ``|τ − J_tᵀF − J_rᵀn|`` for each link.
    """
    nv = jacobian.shape[1]
    f0, f1, f2 = force[0], force[1], force[2]
    squared = f0 * f0 + f1 * f1 + f2 * f2
    along = np.empty(nv)
    for n in range(nv):
        along[n] = jacobian[0, n] * f0 + jacobian[1, n] * f1 + jacobian[2, n] * f2
    for k in range(joints.shape[0]):
        carried = carrying[joints[k]]
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        b0 = b1 = b2 = 0.0
        for n in range(nv):
            if carried[n] == 0.0:
                continue
            left = residual[n] - along[n]
            w0, w1, w2 = jacobian[3, n], jacobian[4, n], jacobian[5, n]
            a00 += w0 * w0
            a01 += w0 * w1
            a02 += w0 * w2
            a11 += w1 * w1
            a12 += w1 * w2
            a22 += w2 * w2
            b0 += w0 * left
            b1 += w1 * left
            b2 += w2 * left
        # The symmetric 3 x 3 system by its adjugate.
        c00 = a11 * a22 - a12 * a12
        c01 = a02 * a12 - a01 * a22
        c02 = a01 * a12 - a02 * a11
        c11 = a00 * a22 - a02 * a02
        c12 = a01 * a02 - a00 * a12
        c22 = a00 * a11 - a01 * a01
        det = a00 * c00 + a01 * c01 + a02 * c02
        m0 = (c00 * b0 + c01 * b1 + c02 * b2) / det
        m1 = (c01 * b0 + c11 * b1 + c12 * b2) / det
        m2 = (c02 * b0 + c12 * b1 + c22 * b2) / det
        total = 0.0
        for n in range(nv):
            if carried[n] == 0.0:
                gap = residual[n]
            else:
                gap = (
                    residual[n]
                    - along[n]
                    - (jacobian[3, n] * m0 + jacobian[4, n] * m1 + jacobian[5, n] * m2)
                )
            total += gap * gap
        unexplained[k] = np.sqrt(total)
        p0, p1, p2 = origins[k, 0], origins[k, 1], origins[k, 2]
        n0 = m0 - (p1 * f2 - p2 * f1)
        n1 = m1 - (p2 * f0 - p0 * f2)
        n2 = m2 - (p0 * f1 - p1 * f0)
        moments[k, 0], moments[k, 1], moments[k, 2] = n0, n1, n2
        # METHOD.md 3.3: the point nearest the origin is (F × n)/|F|².
        points[k, 0] = p0 + (f1 * n2 - f2 * n1) / squared
        points[k, 1] = p1 + (f2 * n0 - f0 * n2) / squared
        points[k, 2] = p2 + (f0 * n1 - f1 * n0) / squared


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
    # Every joint's motion in world axes at the world's origin (data.J), the kinematics with it;
    # a link's Jacobian is the columns of the joints that carry it.
    pin.computeJointJacobians(model, data, q)
    frames = [robot.frame_id(link) for link in links]
    joints = np.array([robot.parent_joint(f) for f in frames], dtype=np.int64)
    origins = np.array([pin.updateFramePlacement(model, data, f).translation for f in frames])
    points = np.empty((len(frames), 3))
    moments = np.empty((len(frames), 3))
    unexplained = np.empty(len(frames))
    lines_of_action_kernel(
        data.J,
        robot.carrying_columns(),
        joints,
        np.asarray(residual, dtype=float),
        force,
        origins,
        points,
        moments,
        unexplained,
    )
    direction = force / magnitude
    return [
        LineOfAction(
            link,
            points[k],
            direction,
            force,
            moments[k],
            float(unexplained[k]),
        )
        for k, link in enumerate(links)
    ]
