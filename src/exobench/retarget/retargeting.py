"""`retarget_markers`: a human marker recording in, a feasible robot joint trajectory out.

1. The recording's markers are mapped to landmarks on the robot (`MarkerMap`).
2. The morphing and the motion are identified together (`identify_morphing`).
3. The motion is made feasible on the real robot with the load and the device as point masses
   (`make_feasible`): planted soles, limits, static torques within the motors', CoM margin, no
   self-collision.
4. Its feasibility is measured (`assess_motion`). Where the model's ZMP leaves the support
   polygon, or a joint needs more torque than its motor gives, the motion is too fast for the
   robot at the person's pace: it is slowed by the smallest factor that brings both within
   bounds (`time_scale`), and the verdict says so.
   Anything else that fails is named in the verdict with the frames and times where it does.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from threadpoolctl import threadpool_limits

from exobench.errors import RetargetError
from exobench.io.config_file import StrictConfig
from exobench.io.marker_data import MarkerData
from exobench.motion.trajectory import JointTrajectory
from exobench.retarget.feasibility import FeasibilityConfig, FeasibleMotion, make_feasible
from exobench.retarget.identification import IdentificationResult, identify_morphing
from exobench.retarget.landmarks import robot_landmarks
from exobench.retarget.marker_map import load_marker_map
from exobench.retarget.morphed_model import marker_sites
from exobench.retarget.motion_quality import MotionQuality, assess_motion, at_pace
from exobench.retarget.segments import robot_segments
from exobench.retarget.self_collision import SelfCollisionModel
from exobench.retarget.static_torque_limit import contact_free_joints
from exobench.retarget.up_axis import UpAxis, check_upright, to_z_up
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

TIME_SCALES = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0)
"""The slow-downs tried when the ZMP leaves the polygon at the person's pace [-]."""


class RetargetConfig(StrictConfig):
    """How a recording is put on the robot.

    Attributes:
        marker_map: A YAML marker map (null: the built-in Plug-in-Gait-like set).
        up_axis: The recording's vertical axis (``z``; ``y`` for OpenSim-style TRC files).
        frame_step: Use every n-th frame of the recording.
        feasibility: The feasibility stage.
        com_margin_min_m: Least CoM margin the verdict accepts [m].
        zmp_margin_min_m: Least ZMP margin the verdict accepts [m].
        torque_ratio_max: Largest share of an effort limit a joint's torque may take along the
            motion [-].
        foot_slip_max_m: Largest planted-sole slip the verdict accepts [m].
        self_collision_min_m: Least link distance the verdict accepts [m].
        marker_rms_max_m: Largest marker RMS after morphing the verdict accepts [m].
        planted_foot_max_m: How far a marker on a foot may move on the floor for the foot to
            count as planted [m].
    """

    marker_map: Path | None = None
    up_axis: UpAxis = "z"
    frame_step: int = Field(default=1, ge=1, le=20)
    feasibility: FeasibilityConfig = FeasibilityConfig()
    com_margin_min_m: float = Field(default=0.01, ge=0.0)
    zmp_margin_min_m: float = Field(default=0.01, ge=0.0)
    torque_ratio_max: float = Field(default=1.0, gt=0.0, le=1.0)
    foot_slip_max_m: float = Field(default=0.002, gt=0.0)
    self_collision_min_m: float = Field(default=0.0, ge=0.0)
    marker_rms_max_m: float = Field(default=0.02, gt=0.0)
    planted_foot_max_m: float = Field(default=0.03, gt=0.0)


@dataclass(frozen=True)
class RetargetResult:
    """A retargeted recording.

    Attributes:
        trajectory: The robot's joint trajectory (at the retimed pace).
        motion: The feasible motion (base included) on the real robot.
        identification: The morphing and the motion on the morphed robot.
        quality: The feasibility figures at the retimed pace.
        quality_at_recorded_pace: The same at the person's pace.
        marker_names: The recording's markers used, in site order.
        markers_m: (frames x markers x 3) their positions at the frames used [m].
        rate_hz: Frame rate of the frames used, at the person's pace [Hz].
        time_scale: How much slower than the person the robot moves [-].
        problems: What keeps the motion from being feasible (empty: feasible).
    """

    trajectory: JointTrajectory
    motion: FeasibleMotion
    identification: IdentificationResult
    quality: MotionQuality
    quality_at_recorded_pace: MotionQuality
    marker_names: tuple[str, ...]
    markers_m: FloatArray
    rate_hz: float
    time_scale: float
    problems: tuple[str, ...]

    @property
    def verdict(self) -> str:
        """``ok``, or what keeps the motion from being feasible."""
        return "ok" if not self.problems else "; ".join(self.problems)


def _start_configuration(robot: RobotModel, links: list[str], first: FloatArray) -> FloatArray:
    """The robot at rest with its base where the recording's pelvis markers start.

    At rest its joints are at zero but for the description's ``standing_joints_rad`` (the arms
    beside the body): a robot whose zero posture holds the forearms level (G1) would otherwise
    start the marker fit far from a person's hanging arms.
    """
    joints = np.zeros(robot.n_joints)
    for name, angle in robot.description.standing_joints_rad.items():
        joints[robot.joint_index(name)] = angle
    q0: FloatArray = np.asarray(robot.configuration(joints), dtype=float)
    pelvis_link = robot.description.frames.get("pelvis", "")
    pelvis = [k for k, link in enumerate(links) if link == pelvis_link]
    seen = [k for k in pelvis if np.all(np.isfinite(first[k]))]
    chosen = seen or [k for k in range(len(links)) if np.all(np.isfinite(first[k]))]
    if not chosen:
        raise RetargetError("the recording's first frame has no marker")
    q0[:3] = np.mean(first[chosen], axis=0)
    return q0


def moving_feet(
    marker_links: list[str],
    sole_links: dict[str, str],
    positions: FloatArray,
    tolerance_m: float,
) -> dict[str, tuple[float, int]]:
    """Feet whose markers move on the floor farther than ``tolerance_m`` from where they stood.

    A foot's markers are those on its sole's link, whatever the marker set calls them.

    Args:
        marker_links: The link each marker is on, in the order of ``positions``.
        sole_links: Each side's sole link.
        positions: (frames x markers x 3) positions [m].
        tolerance_m: How far a marker may move on the floor [m].

    Returns:
        For each such side: the largest displacement [m] and its frame.
    """
    moved: dict[str, tuple[float, int]] = {}
    for side, link in sole_links.items():
        worst, frame = 0.0, 0
        for index in (k for k, on in enumerate(marker_links) if on == link):
            track = positions[:, index, :2]
            seen = np.flatnonzero(np.all(np.isfinite(track), axis=1))
            if seen.size < 2:
                continue
            distance = np.linalg.norm(track[seen] - track[seen[0]], axis=1)
            if distance.max() > worst:
                worst, frame = float(distance.max()), int(seen[np.argmax(distance)])
        if worst > tolerance_m:
            moved[side] = (worst, frame)
    return moved


def _on_legs(robot: RobotModel, links: list[str]) -> list[bool]:
    """Whether each link is on a leg.

    On a leg: its joint is actuated and has a sole below it (`contact_free_joints` leaves it out).
    """
    model = robot.pinocchio
    free = set(contact_free_joints(robot))
    joints = [model.names[model.frames[model.getFrameId(link)].parentJoint] for link in links]
    return [j in robot.joint_names and j not in free for j in joints]


def _problems(
    quality: MotionQuality,
    identification: IdentificationResult,
    config: RetargetConfig,
    rate_hz: float,
    time_scale: float | None,
    feet_moved: dict[str, tuple[float, int]],
    legs_seen: bool,
) -> list[str]:
    def at(name: str) -> str:
        frame = quality.worst_frame[name]
        return f"frame {frame}, t = {frame / rate_hz:.2f} s"

    problems = []
    if identification.marker_rms_m > config.marker_rms_max_m:
        problems.append(
            f"the markers fit the morphed robot to {100 * identification.marker_rms_m:.1f} cm RMS "
            f"(more than {100 * config.marker_rms_max_m:.1f} cm): check the marker map"
        )
    if quality.limit_violations:
        problems.append(
            f"{quality.limit_violations} joint samples beyond their limits ({at('limits')})"
        )
    if quality.velocity_violations:
        problems.append(
            f"{quality.velocity_violations} joint samples faster than their limits "
            f"({at('velocity')})"
        )
    if quality.com_margin_min_m < config.com_margin_min_m:
        problems.append(
            f"the centre of mass comes within {100 * quality.com_margin_min_m:.1f} cm of the "
            f"support polygon's edge ({at('com_margin')}; "
            f"margin {100 * config.com_margin_min_m:.1f} cm)"
        )
    if quality.torque_ratio_max > config.torque_ratio_max:
        problems.append(
            f"{quality.torque_joint} needs {100 * quality.torque_ratio_max:.0f} % of its effort "
            f"limit ({at('torque')}; the motors give at most "
            f"{100 * config.torque_ratio_max:.0f} %)"
        )
    if time_scale is None and quality.zmp_margin_min_m < config.zmp_margin_min_m:
        margin = quality.zmp_margin_min_m
        where = (
            f"leaves the support polygon by {-100 * margin:.1f} cm"
            if margin < 0
            else f"comes within {100 * margin:.1f} cm of its edge (margin "
            f"{100 * config.zmp_margin_min_m:.1f} cm)"
        )
        problems.append(
            f"the ZMP {where} even at {TIME_SCALES[-1]:g} times slower ({at('zmp_margin')})"
        )
    if not legs_seen:
        problems.append(
            "no marker is on a leg: the recording does not say where the person stands (a seated "
            "or upper-body recording); the robot stands on its soles under its pelvis"
        )
    for side, (moved, frame) in feet_moved.items():
        problems.append(
            f"the person's {side} foot moves {100 * moved:.0f} cm from where it stood (frame "
            f"{frame}, t = {frame / rate_hz:.2f} s): the robot keeps both soles planted and "
            "cannot step"
        )
    if quality.foot_slip_max_m > config.foot_slip_max_m:
        problems.append(
            f"a planted sole slides {1000 * quality.foot_slip_max_m:.1f} mm ({at('foot_slip')})"
        )
    if quality.self_collision_min_m < config.self_collision_min_m:
        a, b = quality.closest_links
        problems.append(
            f"{a} and {b} collide ({1000 * quality.self_collision_min_m:.1f} mm, "
            f"{at('self_collision')})"
        )
    return problems


def retarget_markers(
    markers: MarkerData,
    robot: RobotModel,
    config: RetargetConfig | None = None,
    progress: Callable[[str], None] | None = None,
) -> RetargetResult:
    """Put a marker recording on the robot.

    Args:
        markers: The recording (its vertical axis is ``config.up_axis``).
        robot: The robot model, the load and the device as point masses.
        config: The retargeting.
        progress: Called with a line of text at each stage.

    Returns:
        The robot's trajectory, the morphing, the feasibility figures and the verdict.

    Raises:
        MarkerMapError: If a marker cannot be placed on the robot.
        RetargetError: If the recording has too few frames or no marker.
    """
    # Its matrices are small (a frame's normal equations, a QP of 50 unknowns): a multithreaded
    # BLAS only adds hand-offs between threads (on 2 cores the identification took 16 s with
    # OpenBLAS's threads against 1.5 s on one).
    with threadpool_limits(limits=1, user_api="blas"):
        return _retarget_markers(markers, robot, config or RetargetConfig(), progress)


def _retarget_markers(
    markers: MarkerData,
    robot: RobotModel,
    config: RetargetConfig,
    progress: Callable[[str], None] | None,
) -> RetargetResult:
    say = progress or (lambda _: None)
    builtin = robot_landmarks(robot)
    segments = robot_segments(robot)
    landmarks = load_marker_map(config.marker_map).landmarks(markers.names, builtin)
    if len(landmarks) < 3:
        raise RetargetError(
            f"only {len(landmarks)} of the recording's markers are on the body",
            hint="map more markers to landmarks (see the marker map format in docs/retarget.md)",
        )
    model = robot.pinocchio
    sites = marker_sites(model, landmarks, segments)
    order = [markers.names.index(site.name) for site in sites]
    positions = to_z_up(markers.positions_m[:: config.frame_step][:, order], config.up_axis)
    trunk_link = robot.description.frames.get("trunk", "")
    on_legs = _on_legs(robot, [site.link for site in sites])
    check_upright(positions, on_legs, [site.link == trunk_link for site in sites])
    rate = markers.rate_hz / config.frame_step
    if positions.shape[0] < 4:
        raise RetargetError(f"the recording has {positions.shape[0]} frames; at least 4 are needed")
    q0 = _start_configuration(robot, [s.link for s in sites], positions[0])
    say(f"identifying the morphing and the motion ({positions.shape[0]} frames)")
    identification = identify_morphing(
        model, sites, segments, positions, q0, landmarks, progress=say
    )
    say("making the motion feasible on the robot")
    collisions = SelfCollisionModel(robot)
    feasible = make_feasible(robot, identification.fit.q, rate, config.feasibility, collisions)
    say("measuring its feasibility")
    recorded = assess_motion(robot, feasible.q, rate, feasible.soles, feasible.polygon, collisions)
    quality, time_scale = recorded, None
    for scale in TIME_SCALES:
        if scale != 1.0:
            quality = at_pace(recorded, robot, feasible.q, rate / scale, feasible.polygon)
        if (
            quality.zmp_margin_min_m >= config.zmp_margin_min_m
            and quality.torque_ratio_max <= config.torque_ratio_max
        ):
            time_scale = scale
            break
    soles = {side: sole.link for side, sole in robot.soles.items()}
    moved = moving_feet([site.link for site in sites], soles, positions, config.planted_foot_max_m)
    problems = _problems(quality, identification, config, rate, time_scale, moved, any(on_legs))
    scale = time_scale or 1.0
    times = markers.first_time_s + scale * np.arange(feasible.q.shape[0]) / rate
    trajectory = JointTrajectory(times - times[0], robot.joint_names, feasible.q[:, 7:])
    return RetargetResult(
        trajectory=trajectory,
        motion=feasible,
        identification=identification,
        quality=quality,
        quality_at_recorded_pace=recorded,
        marker_names=tuple(site.name for site in sites),
        markers_m=positions,
        rate_hz=rate,
        time_scale=scale,
        problems=tuple(problems),
    )
