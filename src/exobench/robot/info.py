"""A text description of a robot model: joints, limits, masses, frames and sensors."""

from __future__ import annotations

import math

import numpy as np

from exobench.robot.model import RobotModel
from exobench.robot.urdf import parse_urdf, read_link_masses


def describe_robot(robot: RobotModel) -> str:
    """What `exobench robot info` prints.

    Args:
        robot: The model.

    Returns:
        Several lines of text.
    """
    model = robot.pinocchio
    groups = {j: g for g, joints in robot.description.joint_groups.items() for j in joints}
    lower, upper = robot.joint_position_limits()
    effort = robot.joint_effort_limits()
    velocity = np.asarray(model.velocityLimit[robot.base_dofs :])
    lines = [
        f"robot       {robot.description.name}",
        f"urdf        {robot.urdf_path}",
        f"base        {'fixed (on a stand)' if robot.fixed_base else 'free-flyer'}",
        f"total mass  {robot.total_mass_kg:.3f} kg",
        f"joints      {robot.n_joints} actuated (nq={robot.nq}, nv={robot.nv})",
        "",
        f"{'joint':<14} {'group':<11} {'lower[deg]':>10} {'upper[deg]':>10} "
        f"{'effort[Nm]':>10} {'vel[rad/s]':>10}",
    ]
    for i, name in enumerate(robot.joint_names):
        lines.append(
            f"{name:<14} {groups.get(name, '-'):<11} {math.degrees(lower[i]):>10.1f} "
            f"{math.degrees(upper[i]):>10.1f} {effort[i]:>10.1f} {velocity[i]:>10.2f}"
        )
    lines += ["", f"{'link':<16} {'mass[kg]':>9}"]
    for link, mass in read_link_masses(parse_urdf(robot.urdf_path)).items():
        if mass > 0:
            lines.append(f"{link:<16} {mass:>9.3f}")
    for point in robot.point_masses:
        lines.append(f"{point.name:<16} {point.mass_kg:>9.3f}  (point mass on {point.frame})")
    lines += ["", "named frames"]
    for role, frame_name in sorted(robot.description.frames.items()):
        lines.append(f"  {role:<18} {frame_name}")
    lines += ["", "sensors"]
    frames = robot.description.frames
    for side in robot.soles:
        sensor = frames.get(f"{side}_ft_sensor", "-")
        lines.append(f"  {side + ' ankle 6-axis F/T':<26}at {sensor}")
    if "imu_gyrometer" in frames:
        lines.append(f"  {'base gyro (3-axis)':<26}at {frames['imu_gyrometer']}")
    if "imu_accelerometer" in frames:
        lines.append(f"  {'base accelerometer':<26}at {frames['imu_accelerometer']}")
    lines.append(
        f"  joint encoders and joint torque (servo current) on all {robot.n_joints} joints"
    )
    lines += ["", "soles"]
    for sole in robot.soles.values():
        c = sole.center_m
        lines.append(
            f"  {sole.side:<6} on {sole.link}: centre ({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m, "
            f"{2 * sole.half_extents_m[0]:.3f} x {2 * sole.half_extents_m[1]:.3f} m"
        )
    return "\n".join(lines)
