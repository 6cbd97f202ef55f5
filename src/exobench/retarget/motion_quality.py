"""How feasible a robot motion is: limits, balance (CoM and ZMP), planted soles, self-collision.

The ZMP is the model's: the ground wrench that the whole-body dynamics need along the trajectory
(Pinocchio's RNEA on the free-flyer, velocities and accelerations by central differences on the
configuration manifold), put on the floor ``z = 0``: ``x = −n_y / f_z``, ``y = n_x / f_z`` with
the moment ``n`` about the world origin.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.retarget.self_collision import SelfCollisionModel
from exobench.retarget.support_polygon import SupportPolygon
from exobench.robot.dynamics import center_of_mass, frame_placement
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MotionQuality:
    """The feasibility figures of a robot motion.

    Attributes:
        frames: Number of frames.
        limit_violations: Joint samples outside the position limits.
        velocity_violations: Joint samples faster than the velocity limits.
        com_margin_min_m: Least distance of the CoM inside the support polygon [m].
        zmp_margin_min_m: Least distance of the ZMP inside the support polygon [m].
        foot_slip_max_m: Largest horizontal displacement of a planted sole [m].
        foot_penetration_max_m: Deepest a sole went below the floor [m].
        self_collision_min_m: Least distance between links that may touch [m].
        closest_links: The pair of links at that distance.
        com_m: (frames x 2) CoM on the floor [m].
        zmp_m: (frames x 2) ZMP [m].
        worst_frame: Frame index where each figure is at its worst, by figure name.
    """

    frames: int
    limit_violations: int
    velocity_violations: int
    com_margin_min_m: float
    zmp_margin_min_m: float
    foot_slip_max_m: float
    foot_penetration_max_m: float
    self_collision_min_m: float
    closest_links: tuple[str, str]
    com_m: FloatArray
    zmp_m: FloatArray
    worst_frame: dict[str, int]


def zero_moment_point(robot: RobotModel, q: FloatArray, rate_hz: float) -> FloatArray:
    """The ZMP of the model along a trajectory (frames x 2) [m]."""
    model, data = robot.pinocchio, robot.create_data()
    dt = 1.0 / rate_hz
    n = q.shape[0]
    zmp = np.zeros((n, 2))
    for t in range(n):
        before, after = q[max(t - 1, 0)], q[min(t + 1, n - 1)]
        span = (min(t + 1, n - 1) - max(t - 1, 0)) * dt
        v = pin.difference(model, before, after) / span if span > 0 else np.zeros(model.nv)
        forward = pin.difference(model, q[t], after)
        backward = pin.difference(model, before, q[t])
        a = (forward - backward) / dt**2 if 0 < t < n - 1 else np.zeros(model.nv)
        tau = pin.rnea(model, data, q[t], v, a)
        # The free-flyer's wrench is in the base frame, about the base origin.
        base = pin.XYZQUATToSE3(q[t][:7])
        force = base.rotation @ tau[:3]
        moment = base.rotation @ tau[3:6] + np.cross(base.translation, force)
        zmp[t] = (-moment[1] / force[2], moment[0] / force[2]) if force[2] > 1e-6 else np.nan
    return zmp


def zmp_margins(zmp: FloatArray, polygon: SupportPolygon) -> FloatArray:
    """Each ZMP's distance inside the polygon [m] (−inf where the ground carries nothing)."""
    return np.array([polygon.margin(z) if np.all(np.isfinite(z)) else -np.inf for z in zmp])


def at_pace(
    quality: MotionQuality,
    robot: RobotModel,
    q: FloatArray,
    rate_hz: float,
    polygon: SupportPolygon,
) -> MotionQuality:
    """The same figures for the motion played at another frame rate (only the ZMP changes)."""
    zmp = zero_moment_point(robot, q, rate_hz)
    margin = zmp_margins(zmp, polygon)
    worst = quality.worst_frame | {"zmp_margin": int(np.argmin(margin))}
    return replace(quality, zmp_margin_min_m=float(margin.min()), zmp_m=zmp, worst_frame=worst)


def assess_motion(
    robot: RobotModel,
    q: FloatArray,
    rate_hz: float,
    soles: dict[str, pin.SE3],
    polygon: SupportPolygon,
    collisions: SelfCollisionModel,
) -> MotionQuality:
    """Every feasibility figure of a motion whose soles are planted at ``soles``.

    Args:
        robot: The robot model, loads and device as point masses.
        q: (frames x nq) the motion.
        rate_hz: Frame rate [Hz].
        soles: Where the soles are planted.
        polygon: Their support polygon.
        collisions: The self-collision model.

    Returns:
        The figures.
    """
    model, data = robot.pinocchio, robot.create_data()
    joints = q[:, 7:]
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    outside = (joints < lower - 1e-6) | (joints > upper + 1e-6)
    velocity = np.abs(np.diff(joints, axis=0)) * rate_hz
    too_fast = velocity > model.velocityLimit[6:] * (1 + 1e-6)
    com = np.array([center_of_mass(robot, data, q_t)[:2] for q_t in q])
    zmp = zero_moment_point(robot, q, rate_hz)
    com_margin = np.array([polygon.margin(c) for c in com])
    zmp_margin = zmp_margins(zmp, polygon)
    slip = np.zeros(q.shape[0])
    depth = np.zeros(q.shape[0])
    for t, q_t in enumerate(q):
        for side, planted in soles.items():
            now = frame_placement(robot, data, q_t, f"{side}_sole")
            slip[t] = max(
                slip[t], float(np.linalg.norm((now.translation - planted.translation)[:2]))
            )
            hx, hy = robot.soles[side].half_extents_m
            corners = [now.act(np.array([dx, dy, 0.0]))[2] for dx in (hx, -hx) for dy in (hy, -hy)]
            depth[t] = max(depth[t], -min(corners))
    closest = [collisions.closest(q_t) for q_t in q]
    distances = np.array([c.distance_m for c in closest])
    worst_collision = int(np.argmin(distances))
    return MotionQuality(
        frames=q.shape[0],
        limit_violations=int(outside.sum()),
        velocity_violations=int(too_fast.sum()),
        com_margin_min_m=float(com_margin.min()),
        zmp_margin_min_m=float(zmp_margin.min()),
        foot_slip_max_m=float(slip.max()),
        foot_penetration_max_m=float(max(depth.max(), 0.0)),
        self_collision_min_m=float(distances[worst_collision]),
        closest_links=closest[worst_collision].links,
        com_m=com,
        zmp_m=zmp,
        worst_frame={
            "com_margin": int(np.argmin(com_margin)),
            "zmp_margin": int(np.argmin(zmp_margin)),
            "foot_slip": int(np.argmax(slip)),
            "self_collision": worst_collision,
            "limits": int(np.argmax(outside.any(axis=1))) if outside.any() else -1,
            "velocity": int(np.argmax(too_fast.any(axis=1))) + 1 if too_fast.any() else -1,
        },
    )
