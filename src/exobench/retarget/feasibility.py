"""The retargeted motion made feasible for the real robot: planted soles, balance, limits.

The identified motion lives on the morphed (stretched) robot. On the real robot, loads and
device included as point masses, each frame is solved by differential IK (Pink, QP by DAQP):
the joints follow the identified angles (posture task, low-passed against marker jitter), both
soles stay flat where they were planted on the floor (high-cost frame tasks), the joint
position and velocity limits hold (Pink's limits, given to the QP as bounds:
`solve_ik_boxed`), the centre of mass stays inside the support polygon shrunk by the margin
(`CenterOfMassSupportLimit`, an inequality: it does nothing while the CoM is well inside, so it
never resists a balanced motion), the torques that hold each
posture stay within a share of the motors' effort limits (`StaticTorqueLimit`), and a control
barrier keeps the links that may touch apart (`SelfCollisionModel`, Pink's self-collision
barrier with its Jacobian in array form).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pink.limits import Limit
from pydantic import Field
from scipy.signal import butter, filtfilt

from exobench.errors import RetargetError
from exobench.io.config_file import StrictConfig
from exobench.retarget.boxed_ik import solve_ik_boxed
from exobench.retarget.com_support_limit import CenterOfMassSupportLimit
from exobench.retarget.joint_posture_task import JointPostureTask
from exobench.retarget.self_collision import SelfCollisionModel
from exobench.retarget.self_collision_barrier import (
    DistanceConfiguration,
    WholeArraySelfCollisionBarrier,
)
from exobench.retarget.sole_closure import replant_soles
from exobench.retarget.static_torque_limit import StaticTorqueLimit
from exobench.retarget.support_polygon import SupportPolygon
from exobench.robot.dynamics import frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import solve_standing_posture

FloatArray = NDArray[np.float64]


class FeasibilityConfig(StrictConfig):
    """How the motion is made feasible.

    Attributes:
        com_margin_m: Least distance of the CoM from the support polygon's edges [m].
        smoothing_cutoff_hz: Low-pass cutoff of the identified joint angles [Hz].
        output_cutoff_hz: Low-pass cutoff of the solved joint angles [Hz]: the per-frame QPs
            chatter where a limit or the barrier engages, and a ZMP from differentiated angles
            shows it; lifting moves below it.
        effort_ratio: Share of each effort limit the torque holding a posture may take (the
            rest is left to the motion's dynamics and to the evaluation's tracker) [-].
        iterations: IK iterations per frame (four: with three, Talos's QPs chattered where
            its torso's limit, its torque bound and the barrier engaged together, and the
            filtered motion needed 104 % of the torso's motor).
        foot_cost: Cost of the sole tasks (the posture task costs 1) [-]; 10⁴ holds the soles
            where the barrier pushes a leg aside (at 100 a Talos sole slid 3.7 mm).
        self_collision_min_m: Least distance kept between links that may touch [m].
        self_collision_pairs: How many of the closest pairs the barrier watches per step.
        self_collision_watch_m: Pairs that stay farther apart than this all along the
            identified motion are not watched by the barrier (the result is checked against
            every pair all the same) [m].
    """

    com_margin_m: float = Field(default=0.05, ge=0.0, le=0.1)
    smoothing_cutoff_hz: float = Field(default=6.0, gt=0.0)
    output_cutoff_hz: float = Field(default=2.0, gt=0.0)
    effort_ratio: float = Field(default=0.85, gt=0.0, le=1.0)
    iterations: int = Field(default=4, ge=1, le=20)
    foot_cost: float = Field(default=10000.0, gt=0.0)
    self_collision_min_m: float = Field(default=0.01, ge=0.0, le=0.1)
    self_collision_pairs: int = Field(default=8, ge=1, le=64)
    self_collision_watch_m: float = Field(default=0.15, gt=0.0)


_WATCH_PASSES = 3
"""How often the motion is solved at most, each pass watching the pairs the last brought near."""


def _pair_set(geometry: pin.GeometryModel) -> set[tuple[int, int]]:
    """A geometry model's collision pairs, as pairs of geometry indices."""
    return {(pair.first, pair.second) for pair in geometry.collisionPairs}


def smooth_joint_angles(q: FloatArray, rate_hz: float, cutoff_hz: float) -> FloatArray:
    """Zero-phase 4th-order Butterworth low-pass of the joint angles (the base is left as is)."""
    out = q.copy()
    if q.shape[0] < 16 or cutoff_hz >= 0.5 * rate_hz:
        return out
    b, a = butter(2, cutoff_hz / (0.5 * rate_hz))
    out[:, 7:] = filtfilt(
        b, a, q[:, 7:], axis=0, padlen=min(3 * max(len(a), len(b)), q.shape[0] - 1)
    )
    return out


def rate_limit_joint_angles(
    q: FloatArray, rate_hz: float, velocity_limit: FloatArray
) -> FloatArray:
    """The joint angles followed frame by frame no faster than their velocity limits.

    Each frame moves from the last output towards its own angles by at most ``v_max / rate``;
    a motion within the limits comes back unchanged (the base is left as is).

    Args:
        q: (frames x nq) configurations.
        rate_hz: Frame rate [Hz].
        velocity_limit: (nq - 7) the joints' velocity limits [rad/s].
    """
    out = q.copy()
    most = np.asarray(velocity_limit, dtype=float) / rate_hz
    for t in range(1, q.shape[0]):
        out[t, 7:] = out[t - 1, 7:] + np.clip(q[t, 7:] - out[t - 1, 7:], -most, most)
    return out


def planted_sole_targets(robot: RobotModel, q: FloatArray) -> dict[str, pin.SE3]:
    """Each sole at ``q`` put flat on the floor: its x, y and heading kept, z = 0."""
    data = robot.create_data()
    targets = {}
    for side in robot.soles:
        placement = frame_placement(robot, data, q, f"{side}_sole")
        heading = float(np.arctan2(placement.rotation[1, 0], placement.rotation[0, 0]))
        position = placement.translation.copy()
        position[2] = 0.0
        targets[side] = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, heading), position)
    return targets


def support_polygon(robot: RobotModel, soles: dict[str, pin.SE3]) -> SupportPolygon:
    """The support polygon of soles placed at ``soles``."""
    corners = []
    for side, sole in robot.soles.items():
        hx, hy = sole.half_extents_m
        for dx, dy in ((hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)):
            corners.append(soles[side].act(np.array([dx, dy, 0.0]))[:2])
    return SupportPolygon(np.array(corners))


@dataclass(frozen=True)
class FeasibleMotion:
    """The motion on the real robot.

    Attributes:
        q: (frames x nq) configurations.
        soles: Where the soles are planted.
        polygon: Their support polygon.
    """

    q: FloatArray
    soles: dict[str, pin.SE3]
    polygon: SupportPolygon


def make_feasible(
    robot: RobotModel,
    motion: FloatArray,
    rate_hz: float,
    config: FeasibilityConfig | None = None,
    collisions: SelfCollisionModel | None = None,
) -> FeasibleMotion:
    """Solve the motion on the real robot, frame by frame.

    Args:
        robot: The robot model, loads and device as point masses.
        motion: (frames x nq) the identified motion (on the morphed robot).
        rate_hz: Frame rate [Hz].
        config: Costs, margin, smoothing.
        collisions: The self-collision model (built from the URDF when None).

    Returns:
        The configurations of the real robot, soles on the floor, and where they stand.
    """
    from pink.exceptions import NoSolutionFound
    from pink.limits import ConfigurationLimit, VelocityLimit
    from pink.tasks import FrameTask

    config = config or FeasibilityConfig()
    model = robot.pinocchio
    wanted = smooth_joint_angles(motion, rate_hz, config.smoothing_cutoff_hz)
    first = wanted[0].copy()
    first[7:] = np.clip(first[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    soles = planted_sole_targets(robot, first)
    polygon = support_polygon(robot, soles)
    # The settling starts from the robot's own standing posture on those soles, outside every
    # collision hull, so that the barrier holds from the first step (a person's arms may rest
    # where the robot's hulls overlap, and a barrier cannot lead out of an overlap).
    anchor = next(iter(soles))
    standing = solve_standing_posture(robot).joint_positions
    start = configuration_with_foot_fixed(robot, standing, f"{anchor}_sole", soles[anchor])
    collisions = collisions or SelfCollisionModel(robot)
    # Only the pairs that come near along the motion (every 5th frame, the start included):
    # distances and their Jacobians of all 537 pairs at every QP were most of the time.
    samples = np.vstack([start[None], wanted[::5], wanted[-1:]])
    watched = collisions.pairs_near(samples, config.self_collision_watch_m)

    def solve_frames(watched: pin.GeometryModel) -> FloatArray:
        """The QPs frame by frame, the barrier watching ``watched``'s pairs."""
        n_watched = max(min(config.self_collision_pairs, len(watched.collisionPairs)), 1)
        configuration = DistanceConfiguration(
            model,
            robot.create_data(),
            start,
            collision_model=watched,
            collision_data=watched.createData(),
        )
        # A gain of γ [1/s] lets a pair approach its minimum distance no faster than e^{−γt}, and
        # pushes a pair that starts too close apart at that rate: 50 /s recovers a third of the
        # way per 6.7 ms step (the person's arms may rest where the robot's hulls overlap).
        barrier = WholeArraySelfCollisionBarrier(
            n_collision_pairs=n_watched,
            gain=50.0,
            d_min=config.self_collision_min_m,
        )
        guards = [barrier] if len(watched.collisionPairs) else []
        feet = []
        for side, target in soles.items():
            task = FrameTask(
                f"{side}_sole", position_cost=config.foot_cost, orientation_cost=config.foot_cost
            )
            task.set_target(target)
            feet.append(task)
        posture = JointPostureTask(cost=1.0)
        position_limit = ConfigurationLimit(model)
        velocity_limit = VelocityLimit(model)
        balance = CenterOfMassSupportLimit(polygon, config.com_margin_m)
        torque = StaticTorqueLimit(robot, config.effort_ratio)

        def step_velocity(dt: float, limits: list[Limit]) -> FloatArray:
            # Where the constraints cannot all hold in one step (the CoM too far out for the
            # joints' speed, a barrier against a limit), the softest ones yield in turn: first the
            # torque bound, then the balance inequality; the barrier last, since hulls cannot
            # pass through each other and a pair it holds stays held by standing still (dropped
            # first, a Talos gripper went 2-12 cm into a shin). The quality check then reports
            # what failed. The joints' own limits always hold (as the QP's bounds).
            joints = [lim for lim in limits if lim is position_limit or lim is velocity_limit]
            rows = [lim for lim in limits if lim not in joints]
            hard = [lim for lim in rows if lim is not torque]
            attempts: list[tuple[list[Limit], list[Any]]] = [
                (rows, guards),
                (hard, guards),
                ([], guards),
                (rows, []),
                (hard, []),
                ([lim for lim in hard if lim is not balance], []),
            ]
            for chosen, barriers in attempts:
                try:
                    return solve_ik_boxed(
                        configuration, [*feet, posture], dt, joints, chosen, barriers
                    )
                except NoSolutionFound:
                    continue
            raise RetargetError(
                "the robot's limits leave no motion that keeps its soles planted",
                hint="check the recording's frame rate and units",
            )

        def solve(target: FloatArray, dt: float, iterations: int, limits: list[Limit]) -> None:
            posture.set_target(target)
            for _ in range(iterations):
                velocity = step_velocity(dt, limits)
                q = pin.integrate(model, configuration.q, velocity * dt)
                # The QP keeps each step inside the limits up to round-off; do not let it pile up.
                q[7:] = np.clip(q[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
                configuration.update(q)

        # Settle the first frame onto the floor (no velocity limit: this is the start, not a move).
        solve(wanted[0], 0.01, 100, [position_limit, balance, torque])
        solved = np.zeros_like(wanted)
        step = 1.0 / rate_hz / config.iterations
        for t in range(wanted.shape[0]):
            solve(
                wanted[t],
                step,
                config.iterations,
                [position_limit, velocity_limit, balance, torque],
            )
            solved[t] = configuration.q
        return solved

    # The pairs that come near along the identified motion are watched; where the solved
    # motion, which may bend differently (Talos's torso stops at 0.785 rad, its hands then
    # reach down past its shins), brings an unwatched pair closer than the barrier keeps
    # watched ones, it is solved again watching every pair it brought near.
    solved = solve_frames(watched)
    for _ in range(_WATCH_PASSES - 1):
        touching = collisions.pairs_near(solved, config.self_collision_min_m)
        if _pair_set(touching) <= _pair_set(watched):
            break
        samples = np.vstack([samples, solved[::5], solved[-1:]])
        watched = collisions.pairs_near(samples, config.self_collision_watch_m)
        solved = solve_frames(watched)
    # The QPs' chatter out (zero phase), the joints back in their limits, the base where the
    # anchor sole stays planted and the other leg closed onto its sole again. Where the QPs ran
    # a joint at its velocity limit (a twist that the markers hardly see, swinging), the
    # smoothing's overshoot takes it past the limit by a few per cent: the smoothed angles are
    # followed at the limits instead.
    smoothed = rate_limit_joint_angles(
        smooth_joint_angles(solved, rate_hz, config.output_cutoff_hz),
        rate_hz,
        model.velocityLimit[6:],
    )
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    scratch = robot.create_data()
    final = np.array(
        [
            replant_soles(
                robot,
                configuration_with_foot_fixed(
                    robot, np.clip(q[7:], lower, upper), f"{anchor}_sole", soles[anchor], scratch
                ),
                soles,
                anchor,
                scratch,
            )
            for q in smoothed
        ]
    )
    return FeasibleMotion(final, soles, polygon)
