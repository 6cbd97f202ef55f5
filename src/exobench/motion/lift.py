"""The built-in whole-body lifting motion: bent → upright (lift), hold, upright → bent (lower).

The default motion until retargeted human motion arrives. The lift is solved with Pink
(differential inverse kinematics on the Pinocchio model, QP solved by DAQP): both soles stay where
they are, the centre of mass stays above the midpoint of the soles, the joints stay inside their
limits, and a posture task blends from the bent posture to the upright one with a smooth
(cosine) profile. The loads at the wrists are part of the model, so balance accounts for them.
The hold repeats the upright posture and the lowering is the lift played backwards.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np
from pydantic import Field

from exobench.errors import ExobenchError
from exobench.io.cache import cache_dir, write_cache_file
from exobench.io.config_file import StrictConfig
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.dynamics import center_of_mass, frame_placement
from exobench.robot.model import RobotModel
from exobench.robot.posture import PostureConfig


class MotionError(ExobenchError):
    """A motion cannot be generated within the robot's limits and balance."""


class LiftMotionConfig(StrictConfig):
    """The built-in lift.

    Attributes:
        bent: The start (and end) posture (the description's `lift_start`: on JVRC-1 the waist
            bent 0.9 rad (52°), knees 1.0 rad).
        upright: The posture at the top.
        lift_duration_s: Duration of the lift [s].
        hold_duration_s: Duration of the hold at the top [s].
        lower_duration_s: Duration of the lowering [s].
        sample_rate_hz: Samples per second [Hz].
        com_margin_m: Least distance from the centre of mass to the support polygon's edges [m].
    """

    bent: PostureConfig = PostureConfig(name="lift_start")
    upright: PostureConfig = PostureConfig(name="stand")
    lift_duration_s: float = Field(default=4.0, gt=0, le=60)
    hold_duration_s: float = Field(default=4.0, ge=0, le=60)
    lower_duration_s: float = Field(default=4.0, gt=0, le=60)
    sample_rate_hz: float = Field(default=100.0, ge=100, le=1000)
    com_margin_m: float = Field(default=0.02, ge=0, le=0.05)


def _blend(s: float) -> float:
    """Smooth 0 → 1 with zero slope at both ends."""
    return float(0.5 - 0.5 * np.cos(np.pi * s))


def solve_lift(robot: RobotModel, config: LiftMotionConfig, iterations: int = 4) -> JointTrajectory:
    """Solve the lift with Pink and assemble lift, hold and lower.

    Args:
        robot: The robot, loads included as point masses.
        config: The motion.
        iterations: IK iterations per sample.

    Returns:
        The trajectory of all joints with phases ``lift``, ``hold``, ``lower``.

    Raises:
        MotionError: If the solution leaves the joint limits, lets a foot move or the centre of
            mass leave the support polygon with its margin.
    """
    import pink
    from pink.limits import ConfigurationLimit
    from pink.tasks import ComTask, FrameTask, PostureTask

    bent = config.bent.solve(robot)
    upright = config.upright.solve(robot)
    model = robot.pinocchio
    configuration = pink.Configuration(model, robot.create_data(), bent.q.copy())
    feet = []
    for side in ("right", "left"):
        task = FrameTask(f"{side}_sole", position_cost=10.0, orientation_cost=10.0)
        task.set_target_from_configuration(configuration)
        feet.append(task)
    com_task = ComTask(cost=[10.0, 10.0, 0.0])
    posture = PostureTask(cost=0.05)
    limits = [ConfigurationLimit(model)]
    tasks = [*feet, com_task, posture]
    data = robot.create_data()
    support = bent.support_center_m.copy()

    n = round(config.lift_duration_s * config.sample_rate_hz) + 1
    lift = np.zeros((n, robot.n_joints))
    target = bent.q.copy()
    dt = 0.05
    first = robot.nq - robot.n_joints
    lower = robot.pinocchio.lowerPositionLimit[first:]
    upper = robot.pinocchio.upperPositionLimit[first:]
    for k in range(n):
        s = _blend(k / (n - 1))
        target[first:] = (1 - s) * bent.joint_positions + s * (upright.joint_positions)
        posture.set_target(target)
        com = center_of_mass(robot, data, configuration.q)
        com_task.set_target(np.array([support[0], support[1], com[2]]))
        for _ in range(iterations):
            velocity = pink.solve_ik(configuration, tasks, dt, solver="daqp", limits=limits)
            configuration.integrate_inplace(velocity, dt)
            # The QP keeps each step inside the limits up to round-off; do not let it pile up
            # past Pink's tolerance (it refuses the next step then).
            joints = configuration.q[first:]
            inside = np.clip(joints, lower, upper)
            if not np.array_equal(inside, joints):
                q = configuration.q.copy()
                q[first:] = inside
                configuration.update(q)
        lift[k] = robot.joint_positions(configuration.q)
        _check_sample(
            robot, configuration.q, bent.q, config.com_margin_m, k / config.sample_rate_hz
        )

    rate = config.sample_rate_hz
    n_hold = round(config.hold_duration_s * rate)
    n_lower = round(config.lower_duration_s * rate) + 1
    lower = lift[::-1]
    if n_lower != n:
        grid = np.linspace(0.0, 1.0, n_lower)
        lower = np.array(
            [np.interp(grid, np.linspace(0, 1, n), lower[:, j]) for j in range(lift.shape[1])]
        ).T
    hold = np.repeat(lift[-1:], n_hold, axis=0)
    positions = np.vstack([lift, hold, lower[1:]])
    times = np.arange(positions.shape[0]) / rate
    t_lift = (n - 1) / rate
    t_hold = t_lift + n_hold / rate
    phases = (("lift", 0.0, t_lift), ("hold", t_lift, t_hold), ("lower", t_hold, float(times[-1])))
    return JointTrajectory(times, robot.joint_names, positions, phases)


def _check_sample(
    robot: RobotModel, q: np.ndarray, start: np.ndarray, margin: float, time_s: float
) -> None:
    """Raise `MotionError` if a sample breaks a limit, moves a foot or unbalances the robot."""
    lower, upper = robot.joint_position_limits()
    joints = robot.joint_positions(q)
    bad = np.flatnonzero((joints < lower - 1e-6) | (joints > upper + 1e-6))
    if bad.size:
        names = ", ".join(robot.joint_names[i] for i in bad)
        raise MotionError(f"the lift leaves the limits of {names} at t = {time_s:.2f} s")
    data = robot.create_data()
    corners = []
    for side, sole in robot.soles.items():
        now = frame_placement(robot, data, q, f"{side}_sole")
        then = frame_placement(robot, data, start, f"{side}_sole")
        if np.linalg.norm(now.translation - then.translation) > 1e-3:
            raise MotionError(f"the {side} foot moves during the lift (t = {time_s:.2f} s)")
        hx, hy = sole.half_extents_m
        for dx, dy in ((hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)):
            corners.append(now.act(np.array([dx, dy, 0.0]))[:2])
    com = center_of_mass(robot, data, q)[:2]
    # Both soles flat and side by side: the support polygon is their bounding box.
    low, high = np.min(corners, axis=0), np.max(corners, axis=0)
    inside = np.min(np.concatenate([com - low, high - com]))
    if inside < margin:
        raise MotionError(
            f"the centre of mass comes within {inside * 1000:.0f} mm of the support polygon's "
            f"edge at t = {time_s:.2f} s (margin {margin * 1000:.0f} mm)"
        )


def lift_trajectory(robot: RobotModel, config: LiftMotionConfig | None = None) -> JointTrajectory:
    """The lift for ``robot``, from the cache when it was solved before.

    Cached in exobench's cache folder under a hash of the config and the robot (URDF,
    description, inertial parameters, point masses), as a trajectory file; the trajectory
    returned is always the file's, so a cold and a warm cache give the same numbers.
    """
    config = config or LiftMotionConfig()
    key = json.dumps(
        {
            "config": config.model_dump(mode="json"),
            "urdf": str(robot.urdf_path),
            # Its postures, standing arms and joint groups shape the lift as much as the URDF.
            "description": robot.description.model_dump(mode="json"),
            "inertias": robot.inertial_parameters(),
            "masses": [(m.name, m.frame, m.mass_kg, m.offset_m) for m in robot.point_masses],
            "version": 1,
        },
        sort_keys=True,
    )
    digest = hashlib.sha256(key.encode()).hexdigest()[:20]
    path = cache_dir() / "motions" / f"lift-{digest}.csv"
    phases_path = path.with_suffix(".phases.json")
    if not (path.is_file() and phases_path.is_file()):
        trajectory = solve_lift(robot, config)
        path.parent.mkdir(parents=True, exist_ok=True)
        # The phases first: a process that finds the trajectory finds both.
        write_cache_file(
            phases_path, lambda p: p.write_text(json.dumps(trajectory.phases), encoding="utf-8")
        )
        write_cache_file(path, trajectory.save)
    # Always the trajectory as read back from the file: the file's decimals are what every
    # later run gets, so the run that solved the lift gives the same numbers as those after it.
    loaded = JointTrajectory.load(path)
    phases = tuple(
        (str(name), float(t0), float(t1)) for name, t0, t1 in json.loads(phases_path.read_text())
    )
    return JointTrajectory(loaded.times_s, loaded.joint_names, loaded.positions_rad, phases)


__all__ = ["LiftMotionConfig", "MotionError", "lift_trajectory", "solve_lift"]
