"""How feasible a robot motion is: limits, torques, balance (CoM and ZMP), soles, self-collision.

The ZMP is the model's: the ground wrench that the whole-body dynamics need along the trajectory
(Pinocchio's RNEA on the free-flyer, velocities and accelerations by central differences on the
configuration manifold), put on the floor ``z = 0``: ``x = −n_y / f_z``, ``y = n_x / f_z`` with
the moment ``n`` about the world origin. The same RNEA gives the torques of the joints that no
contact enters (`contact_free_joints`: the waist, the neck, the arms), which the motors must give
along the motion; they are compared with the effort limits.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.retarget.self_collision import SelfCollisionModel
from exobench.retarget.static_torque_limit import contact_free_joints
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
        torque_ratio_max: Largest torque of a contact-free joint along the motion over its
            effort limit [-] (above 1: the motors cannot give it).
        torque_joint: The joint at that ratio.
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
    torque_ratio_max: float
    torque_joint: str
    com_margin_min_m: float
    zmp_margin_min_m: float
    foot_slip_max_m: float
    foot_penetration_max_m: float
    self_collision_min_m: float
    closest_links: tuple[str, str]
    com_m: FloatArray
    zmp_m: FloatArray
    worst_frame: dict[str, int]


@dataclass(frozen=True)
class MotionDynamics:
    """What the whole-body dynamics need along a motion.

    Attributes:
        zmp_m: (frames x 2) the ZMP [m] (NaN where the ground carries nothing).
        torque_ratio: (frames x contact-free joints) each joint's torque over its effort limit.
        joints: The contact-free joints, in the columns' order.
    """

    zmp_m: FloatArray
    torque_ratio: FloatArray
    joints: tuple[str, ...]


def motion_dynamics(robot: RobotModel, q: FloatArray, rate_hz: float) -> MotionDynamics:
    """The ZMP and the contact-free joints' torques of the model along a trajectory."""
    model, data = robot.pinocchio, robot.create_data()
    joints = tuple(contact_free_joints(robot))
    rows = [robot.base_dofs + robot.joint_index(j) for j in joints]
    effort = robot.joint_effort_limits()[[robot.joint_index(j) for j in joints]]
    dt = 1.0 / rate_hz
    n = q.shape[0]
    zmp = np.zeros((n, 2))
    ratio = np.zeros((n, len(joints)))
    for t in range(n):
        before, after = q[max(t - 1, 0)], q[min(t + 1, n - 1)]
        span = (min(t + 1, n - 1) - max(t - 1, 0)) * dt
        v = pin.difference(model, before, after) / span if span > 0 else np.zeros(model.nv)
        forward = pin.difference(model, q[t], after)
        backward = pin.difference(model, before, q[t])
        a = (forward - backward) / dt**2 if 0 < t < n - 1 else np.zeros(model.nv)
        tau = pin.rnea(model, data, q[t], v, a)
        ratio[t] = np.abs(tau[rows]) / effort
        # The free-flyer's wrench is in the base frame, about the base origin.
        base = pin.XYZQUATToSE3(q[t][:7])
        force = base.rotation @ tau[:3]
        x, y, z = base.translation
        moment = base.rotation @ tau[3:6]
        # About the world origin: the base moment plus (base origin) × force, its x and y rows.
        moment_x = moment[0] + y * force[2] - z * force[1]
        moment_y = moment[1] + z * force[0] - x * force[2]
        zmp[t] = (-moment_y / force[2], moment_x / force[2]) if force[2] > 1e-6 else np.nan
    return MotionDynamics(zmp, ratio, joints)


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
    """The same figures for the motion played at another frame rate (the dynamics change)."""
    dynamics = motion_dynamics(robot, q, rate_hz)
    margin = zmp_margins(dynamics.zmp_m, polygon)
    ratio = dynamics.torque_ratio
    frame, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = quality.worst_frame | {"zmp_margin": int(np.argmin(margin)), "torque": int(frame)}
    return replace(
        quality,
        zmp_margin_min_m=float(margin.min()),
        zmp_m=dynamics.zmp_m,
        torque_ratio_max=float(dynamics.torque_ratio[frame, joint]),
        torque_joint=dynamics.joints[joint],
        worst_frame=worst,
    )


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
    dynamics = motion_dynamics(robot, q, rate_hz)
    zmp = dynamics.zmp_m
    com_margin = np.array([polygon.margin(c) for c in com])
    zmp_margin = zmp_margins(zmp, polygon)
    torque_frame, torque_joint = np.unravel_index(
        int(np.argmax(dynamics.torque_ratio)), dynamics.torque_ratio.shape
    )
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
        torque_ratio_max=float(dynamics.torque_ratio[torque_frame, torque_joint]),
        torque_joint=dynamics.joints[torque_joint],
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
            "torque": int(torque_frame),
        },
    )
