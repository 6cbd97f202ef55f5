"""`exobench contact`: probes or a worn device touch the robot, the estimator finds them, compared.

Two runs in the simulated world, both of the same motion (standing, the lift, or the bent
posture held): first the robot untouched (the contact-free run the link search's per-joint
thresholds are calibrated from, `calibrate_joint_thresholds`), then with the probes on it (and
the device, where one is worn) while the `ContactEstimator` runs on every reading. The probes'
truth (force and point, every physics step) and the device's (each link's straps summed) give
the figures: the detection's latency (from the first instant the true force exceeds the
detector's on-threshold), the time detected without a true contact (the release after one
aside), the release's latency, and per contact the force's error, the share of its time the
link is right, and the contact point's error.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field, field_validator, model_validator
from scipy.optimize import linear_sum_assignment

from exobench.control.servo import TrajectoryPlaybackController
from exobench.devices import DeviceConfig
from exobench.devices.contact_probe import (
    ContactProbe,
    ContactProbeConfig,
    held_profile,
)
from exobench.errors import InvalidParameterError, format_choices
from exobench.estimation.contact.attachment_forces import DeclaredAttachment
from exobench.estimation.contact.contact_detector import ContactDetectorConfig
from exobench.estimation.contact.contact_estimator import (
    ContactEstimate,
    ContactEstimator,
    ContactEstimatorConfig,
)
from exobench.estimation.contact.contact_link import calibrate_joint_thresholds
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.estimation.contact.joint_drives import JointDrives
from exobench.estimation.contact.multi_contact import residual_weights
from exobench.experiments.contact_monitor import ContactMonitor
from exobench.experiments.device_observability import device_observability
from exobench.experiments.posture_recorder import PostureRecorder, every
from exobench.experiments.run_figures import SnapshotFigures
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.io.timeseries import write_timeseries_csv
from exobench.motion.lift import LiftMotionConfig, lift_trajectory
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig
from exobench.sim.device import device_truth_prefix

FloatArray = NDArray[np.float64]

THESIS_ELBOW_PULL = ContactProbeConfig(
    name="probe",
    link="L_ELBOW_P_S",
    point_in_link_m=(-0.0098, 0.0410, -0.1017),  # on the forearm's outer face, 10 cm down
    direction=(0.3, 1.0, -0.2),
    profile=held_profile(1.0, 2.5, 25.0),
)
"""The thesis's case: 25 N on the left elbow in a fixed direction, held 1.4 s."""


THREE_PUSHES = (
    ContactProbeConfig(
        name="trunk",
        link="WAIST_R_S",
        point_in_link_m=(-0.0761, 0.0, 0.22),
        direction=(0.994, 0.0, 0.107),
        direction_in="link",
        profile=held_profile(1.0, 3.0, 20.0),
    ),
    ContactProbeConfig(
        name="thigh",
        link="L_HIP_Y_S",
        point_in_link_m=(0.0692, 0.0, -0.15),
        direction=(-0.972, 0.0, -0.234),
        direction_in="link",
        profile=held_profile(1.3, 3.0, 25.0),
    ),
    ContactProbeConfig(
        name="forearm",
        link="R_ELBOW_P_S",
        point_in_link_m=(0.0, -0.041, -0.1),
        direction=(0.0, 1.0, 0.0),
        direction_in="link",
        profile=held_profile(1.6, 3.0, 15.0),
    ),
)
"""Three pushes at once (`examples/contact_three_pushes.yaml`): the back of the trunk, the front
of the left thigh and the outer right forearm, 0.3 s apart, held together."""


class ContactScenarioConfig(StrictConfig):
    """A contact scenario.

    Attributes:
        duration_s: Length of the probed run [s].
        calibration_s: Length of the contact-free run the thresholds come from [s] (standing;
            a lift's contact-free run is the whole motion, ``duration_s``).
        motion: What the robot does meanwhile: ``stand`` in its posture; ``lift``: the
            built-in lift played back by the servos from the bent posture, from
            ``lift_start_s``; ``bent``: the lift's bent posture held.
        lift_start_s: When the lift starts [s].
        probe: What touches the robot (one probe; null: none, for a device alone).
        probes: Several probes at once (instead of ``probe``); the estimator's
            ``max_contacts`` tells them apart.
        device: A device the robot wears in the probed run (not in the contact-free one):
            where its straps and cuffs push the robot is estimated too, against their truth
            (each link's straps summed).
        declare_device_attachments: Tell the estimator where the worn device holds the robot
            (each link's anchors, as the device is fitted: `DeclaredAttachment`), so that
            its forces there come from the joint least squares of a frame's wrench and the
            cuffs' forces (`attachment_forces`) instead of single forces searched on the
            surfaces; the links are still found by the search.
        friction_from_calibration: Sweep the joints on a stand first (`exobench calibrate`)
            and raise each joint's threshold to its identified Coulomb friction plus the
            floor; the joints the sweep leaves alone (the fingers) take the largest identified.
        estimator: The estimator's settings.
        robot: The robot.
        sim: The simulated world (friction, noise, sensing).
        render: Render the robot with the true and estimated contacts (``render.png``).
    """

    duration_s: float = Field(default=3.5, gt=0.0, le=600.0)
    calibration_s: float = Field(default=1.5, ge=0.5, le=60.0)
    motion: Literal["stand", "lift", "bent"] = "stand"
    lift_start_s: float = Field(default=0.5, ge=0.0, le=60.0)
    probe: ContactProbeConfig | None = THESIS_ELBOW_PULL
    probes: tuple[ContactProbeConfig, ...] = ()
    device: DeviceConfig | None = None
    declare_device_attachments: bool = False
    friction_from_calibration: bool = False
    estimator: ContactEstimatorConfig = ContactEstimatorConfig(kind="pull")
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    render: bool = True

    @model_validator(mode="after")
    def _one_way_to_say_the_probes(self) -> ContactScenarioConfig:
        if self.probes and "probe" in self.model_fields_set:
            raise ValueError("give either probe or probes, not both")
        names = [p.name for p in self.all_probes]
        if len(set(names)) < len(names):
            raise ValueError(f"probe names must differ: {names}")
        if not names and self.device is None:
            raise ValueError("nothing touches the robot: give a probe, probes or a device")
        if self.declare_device_attachments and (
            self.device is None or self.estimator.max_contacts < 2
        ):
            raise ValueError(
                "declare_device_attachments needs a device and estimator.max_contacts of 2 or "
                "more (the device holds the robot in several places)"
            )
        return self

    @property
    def all_probes(self) -> tuple[ContactProbeConfig, ...]:
        """The probes of the run: ``probes``, or the one ``probe`` (none when it is null)."""
        if self.probes:
            return self.probes
        return (self.probe,) if self.probe is not None else ()

    @property
    def contact_free_s(self) -> float:
        """Length of the contact-free run [s]: a lift's covers the whole motion."""
        return self.duration_s if self.motion == "lift" else self.calibration_s

    @field_validator("estimator")
    @classmethod
    def _pull_unless_said(cls, value: ContactEstimatorConfig) -> ContactEstimatorConfig:
        # A scenario's probes pull (the thesis's cases) unless the config says ``kind``: an
        # ``estimator:`` block that sets only a gain keeps that, not the estimator's own push.
        if "kind" not in value.model_fields_set:
            return value.model_copy(update={"kind": "pull"})
        return value


def _standing(robot: RobotModel) -> FixedPlan:
    return hold_posture(solve_standing_posture(robot))


def _bent(robot: RobotModel) -> FixedPlan:
    return hold_posture(LiftMotionConfig().bent.solve(robot))


def _lifting(start_s: float) -> Callable[[RobotModel], FixedPlan]:
    """The built-in lift played back by the servos from the bent posture, from ``start_s``."""

    def plan(robot: RobotModel) -> FixedPlan:
        motion = LiftMotionConfig()
        bent = motion.bent.solve(robot)
        playback = TrajectoryPlaybackController(
            lift_trajectory(robot, motion), robot.joint_names, bent.joint_positions, start_s
        )
        return FixedPlan(bent.q, playback)

    return plan


def _plan(config: ContactScenarioConfig) -> Callable[[RobotModel], FixedPlan]:
    """The scenario's plan of motion (`ContactScenarioConfig.motion`)."""
    plans = {"stand": _standing, "lift": _lifting(config.lift_start_s), "bent": _bent}
    return plans[config.motion]


def start_configuration(config: ContactScenarioConfig, robot: RobotModel) -> FloatArray:
    """Where the scenario's robot starts (the standing or the bent posture) [Pinocchio q]."""
    return np.asarray(_plan(config)(robot).initial_q, dtype=float)


def _monitored_run(
    config: ContactScenarioConfig,
    believed: RobotModel,
    duration_s: float,
    probes: tuple[ContactProbeConfig, ...],
    thresholds: FloatArray,
    meshes: LinkMeshes | None,
    show_progress: bool,
    label: str,
    worn: bool,
) -> tuple[Any, ContactMonitor]:
    device = config.device if worn else None
    base = Scenario.assemble(config.robot, config.sim, 0.0, device, duration_s, _plan(config))
    devices = (*base.devices, *(ContactProbe(base.robot, probe) for probe in probes))
    scenario = Scenario(base.robot, base.sim, base.plan, duration_s, devices)
    settings = config.estimator
    if worn and config.declare_device_attachments:
        # What the config declares by hand stands; the device's fit adds the other links.
        given = {a.link for a in settings.attachments}
        fitted = tuple(a for a in device_attachments(base.devices) if a.link not in given)
        settings = settings.model_copy(update={"attachments": (*settings.attachments, *fitted)})
    # The estimator knows the robot as the controller does (the model error off the world's),
    # and its drives from their data sheet.
    estimator = ContactEstimator(
        believed, thresholds, settings, meshes, nominal_joint_drives(believed, config.sim)
    )
    monitor = ContactMonitor(estimator)
    plant = scenario.build_plant()
    # The simulator's configuration every period, for the render of the contacts.
    postures = PostureRecorder(plant, every(1))
    run = run_scenario(
        scenario, (monitor, postures), plant=plant, label=label, show_progress=show_progress
    )
    monitor.postures = [p.qpos for p in postures.postures]
    return run, monitor


def device_attachments(devices: tuple[Any, ...]) -> tuple[DeclaredAttachment, ...]:
    """Where worn devices hold the robot, as their fit places them: each link's anchors.

    What whoever straps the device on knows (the device's fit on the robot's model,
    `lumbar_device_fit` for the lumbar frame), not the forces, which the estimator finds.
    """
    by_link: dict[str, list[tuple[float, float, float]]] = {}
    for device in devices:
        for link, anchors in _anchors_by_link(device).items():
            for _, point in anchors:
                x, y, z = (float(c) for c in point)
                by_link.setdefault(link, []).append((x, y, z))
    return tuple(
        DeclaredAttachment(link=link, anchors_m=tuple(anchors)) for link, anchors in by_link.items()
    )


def _anchors_by_link(device: Any) -> dict[str, list[tuple[str, FloatArray]]]:
    """A device's contacts by the robot link they hold: each one's truth stem and anchor."""
    by_link: dict[str, list[tuple[str, FloatArray]]] = {}
    for stem, link, point in getattr(device, "contact_columns", ()):
        by_link.setdefault(link, []).append((stem, point))
    return by_link


def nominal_joint_drives(robot: RobotModel, sim: SimConfig) -> JointDrives:
    """Each joint's armature and viscous friction as its drive's data sheet gives them.

    The world's joints are built from the same figures (`SimConfig.joints`), as a robot's
    drives are sold with theirs; the Coulomb friction, which a data sheet does not pin down, is
    left to the thresholds (identified by a calibration sweep where asked for).
    """
    dynamics = [sim.joints.of(n) for n in robot.joint_names]
    return JointDrives(
        np.array([d.armature_kgm2 for d in dynamics]),
        np.array([d.damping_Nms_per_rad for d in dynamics]),
    )


def contact_truth(run: Any, name: str, times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Probe ``name``'s true force [N] and point [m] (world) at ``times``."""
    truth = run.device_truth
    columns = list(run.device_columns)
    rows = np.clip(np.searchsorted(truth[:, 0], times), 0, truth.shape[0] - 1)

    def column(label: str) -> int:
        # One probe's columns are its own; several carry the probe's name as a prefix too.
        for candidate in (f"{name}_{label}", f"{name}_{name}_{label}"):
            if candidate in columns:
                return columns.index(candidate)
        raise KeyError(f"no truth column {name}_{label}")

    force = np.array([column(f"f{a}_N") for a in "xyz"])
    point = np.array([column(f"p{a}_m") for a in "xyz"])
    return truth[np.ix_(rows, force)], truth[np.ix_(rows, point)]


@dataclass(frozen=True)
class ProbeTruth:
    """One probe's truth at the estimator's readings.

    Attributes:
        name: The probe's name.
        link: The link it touches.
        force_N: Its force, world axes (readings x 3) [N].
        point_m: Where it acts, the estimator's world (readings x 3) [m].
        supported: For a worn device's contact, the readings of its supported hold
            (`supported_readings`); None for a probe.
    """

    name: str
    link: str
    force_N: FloatArray
    point_m: FloatArray
    supported: NDArray[np.bool_] | None = None


def match_contacts(
    estimate: ContactEstimate, truths: list[ProbeTruth], k: int, on_N: float
) -> dict[int, int]:
    """Which estimated contact stands for which touching probe at reading ``k``.

    The probes pressing harder than ``on_N`` and the estimate's contacts are paired by the
    least total distance between their points (Hungarian assignment).

    Returns:
        Probe index to contact index.
    """
    touching = [i for i, t in enumerate(truths) if np.linalg.norm(t.force_N[k]) > on_N]
    if not touching or not estimate.contacts:
        return {}
    distance = np.array(
        [
            [np.linalg.norm(c.point_m - truths[i].point_m[k]) for c in estimate.contacts]
            for i in touching
        ]
    )
    rows, cols = linear_sum_assignment(distance)
    return {touching[r]: int(c) for r, c in zip(rows, cols, strict=True)}


def busiest_reading(
    estimates: list[ContactEstimate], truths: list[ProbeTruth], on_N: float
) -> int | None:
    """The reading to picture (None: no contact was located).

    Mid-way through the time the most probes press while contacts are located.
    """
    pressing = np.sum([np.linalg.norm(t.force_N, axis=1) > on_N for t in truths], axis=0)
    located = [k for k, e in enumerate(estimates) if e.in_contact and e.contacts]
    if not located:
        return None
    most = max(int(pressing[k]) for k in located)
    chosen = [k for k in located if pressing[k] == most]
    return chosen[len(chosen) // 2]


def contact_figures(
    config: ContactScenarioConfig,
    robot: RobotModel,
    truths: list[ProbeTruth],
    estimates: list[ContactEstimate],
) -> dict[str, Any]:
    """The scenario's figures against the truth (`summary.json`'s).

    Detection is judged on the sum of the probes' forces (what the base rows feel); the link,
    the point and the force of each probe against the estimated contact paired with it
    (`match_contacts`).
    """
    times = np.array([e.time_s for e in estimates])
    detected = np.array([e.in_contact for e in estimates])
    total = np.sum([t.force_N for t in truths], axis=0)
    magnitude = np.linalg.norm(total, axis=1)
    on, off = config.estimator.detector.on_N, config.estimator.detector.off_N
    touching = magnitude > on
    period = float(np.median(np.diff(times))) if times.size > 1 else 0.0
    first = np.flatnonzero(touching)
    latency = None
    if first.size:
        after = np.flatnonzero(detected & (times >= times[first[0]]))
        latency = float(times[after[0]] - times[first[0]]) if after.size else None
    # Detected while the true force is below the off-threshold is a false detection, except
    # in the release after a true contact, which lasts by design (the detector's off time and
    # the observer's lag, five time constants): that is the release's latency.
    allowance = config.estimator.detector.off_s + 5.0 / config.estimator.observer_gain_per_s
    pressed = np.flatnonzero(magnitude >= off)
    since = np.full(times.size, np.inf)
    if pressed.size:
        last = np.maximum.accumulate(np.where(magnitude >= off, np.arange(times.size), -1))
        since = np.where(last >= 0, times - times[np.maximum(last, 0)], np.inf)
    releasing = since <= allowance
    false_s = float(np.sum(detected & (magnitude < off) & ~releasing) * period)
    release = None
    if pressed.size:
        end = int(pressed[-1])
        off_after = np.flatnonzero(~detected[end:])
        release = float(times[end + off_after[0]] - times[end]) if off_after.size else None
    # Links are compared as bodies: frames on one joint (a link and its sensor frames) are one.
    model = robot.pinocchio

    def body_of(link: str) -> int:
        return int(model.frames[robot.frame_id(link)].parentJoint)

    right: list[list[bool]] = [[] for _ in truths]
    point_errors: list[list[float]] = [[] for _ in truths]
    force_errors: list[list[float]] = [[] for _ in truths]
    # A worn device's contacts over its supported hold alone: right (or not), force error.
    held_right: list[list[bool]] = [[] for _ in truths]
    held_force: list[list[float]] = [[] for _ in truths]
    line_errors: list[float] = []
    found: list[set[str]] = [set() for _ in truths]
    # A declared attachment's point is the declaration (the truth's own anchors), not a finding.
    declared = [
        config.declare_device_attachments and truth.supported is not None for truth in truths
    ]
    for k, estimate in enumerate(estimates):
        pairs = match_contacts(estimate, truths, k, on) if estimate.in_contact else {}
        for i, truth in enumerate(truths):
            if np.linalg.norm(truth.force_N[k]) <= on:
                continue
            c = pairs.get(i)
            contact = estimate.contacts[c] if c is not None else None
            is_right = contact is not None and body_of(contact.link) == body_of(truth.link)
            right[i].append(is_right)
            held = truth.supported is not None and bool(truth.supported[k])
            if held:
                held_right[i].append(is_right)
            if contact is None:
                continue
            found[i].add(contact.link)
            if not declared[i]:
                point_errors[i].append(float(np.linalg.norm(contact.point_m - truth.point_m[k])))
            error = float(np.linalg.norm(contact.force_N - truth.force_N[k]))
            force_errors[i].append(error)
            if held:
                held_force[i].append(error / float(np.linalg.norm(truth.force_N[k])))
            if estimate.line is not None and len(truths) == 1:
                line_errors.append(estimate.line.distance_to(truth.point_m[k]))

    def median(values: list[float]) -> float | None:
        return float(np.median(values)) if values else None

    every_right = [r for rs in right for r in rs]
    every_point = [e for es in point_errors for e in es]
    every_force = [e for es in force_errors for e in es]
    both = touching & detected
    return {
        "detection_latency_s": latency,
        "false_positive_s": false_s,
        "release_latency_s": release,
        "missed_s": float(np.sum(touching & ~detected) * period),
        "force_error_N": median(every_force),
        "force_error_max_N": float(max(every_force)) if every_force else None,
        "link_accuracy": float(np.mean(every_right)) if every_right else None,
        "line_distance_median_m": median(line_errors),
        "point_error_median_m": median(every_point),
        "point_found_share": float(len(every_point) / max(len(every_right), 1))
        if both.any()
        else None,
        "contacts": [
            {
                "probe": truth.name,
                "truth_link": truth.link,
                "links_found": sorted(found[i]),
                "link_accuracy": float(np.mean(right[i])) if right[i] else None,
                "point_error_median_m": median(point_errors[i]),
                "point_declared": declared[i],
                "force_error_N": median(force_errors[i]),
                "force_peak_N": float(np.linalg.norm(truth.force_N, axis=1).max()),
                **(
                    {
                        "supported_hold_s": float(np.sum(truth.supported) * period),
                        "supported_link_accuracy": float(np.mean(held_right[i]))
                        if held_right[i]
                        else None,
                        "supported_force_error_share": median(held_force[i]),
                    }
                    if truth.supported is not None
                    else {}
                ),
            }
            for i, truth in enumerate(truths)
        ],
    }


def identified_friction(config: ContactScenarioConfig, robot: RobotModel) -> FloatArray:
    """Each joint's Coulomb friction from a calibration sweep of the same robot and world [N·m].

    The joints the sweep leaves alone take the largest friction it identified.
    """
    from exobench.experiments.calibration import CalibrationConfig, calibrate

    _, found = calibrate(CalibrationConfig(robot=config.robot, sim=config.sim), False)
    identified = {f.joint: f.coulomb_Nm for f in found}
    largest = max(identified.values(), default=0.0)
    return np.array([identified.get(name, largest) for name in robot.joint_names])


PROBE_SURFACE_MARGIN_M = 0.05
"""How far from its link's mesh (bounding box) a probe's point may be [m]."""


def check_probe_point(robot: RobotModel, probe: ContactProbeConfig, meshes: LinkMeshes) -> None:
    """The probe touches its link: its point lies on or near the link's mesh.

    Raises:
        InvalidParameterError: If the point is farther than `PROBE_SURFACE_MARGIN_M` from the
            mesh's bounding box (a point in millimetres, or on another link).
    """
    model = robot.pinocchio
    if not model.existFrame(probe.link) and probe.link not in robot.description.frames:
        links = [str(f.name) for f in model.frames if f.type == pin.FrameType.BODY]
        raise InvalidParameterError(
            f"probe.link '{probe.link}' is neither a link of the robot nor a frame role",
            hint=f"links: {format_choices(links)}; roles: "
            f"{format_choices(sorted(robot.description.frames))}",
        )
    link = probe.link if model.existFrame(probe.link) else robot.frame_name(probe.link)
    frame = model.frames[model.getFrameId(link)]
    mesh = meshes.joint_mesh(int(frame.parentJoint))
    if mesh is None:
        return
    point = frame.placement.act(np.asarray(probe.point_in_link_m, dtype=float))
    low, high = mesh.bounds
    distance = float(np.linalg.norm(np.maximum(0.0, np.maximum(low - point, point - high))))
    if distance > PROBE_SURFACE_MARGIN_M:
        raise InvalidParameterError(
            f"probe.point_in_link_m {list(probe.point_in_link_m)} is {distance:.3g} m away from "
            f"link {link}'s surface",
            hint=f"give a point on the link, in metres in its frame (within "
            f"{PROBE_SURFACE_MARGIN_M:g} m of its mesh)",
        )


def calibrated_detector(
    detector: ContactDetectorConfig, floor_N: float, margin: float
) -> ContactDetectorConfig:
    """The detector's thresholds raised above the contact-free run's base force, if it needs.

    A heavier robot settles longer: Talos's contact-free base force is 3.3 N 0.1–0.5 s after
    the start (JVRC-1's 0.24 N), above a sweep's 3 N on JVRC-1's scale, and every push of a
    sweep began with a second of false detection. ``on_N`` becomes at least ``margin`` times the
    floor, ``off_N`` keeps its share of ``on_N``; a detector already above is left as it is.

    Args:
        detector: The configured thresholds.
        floor_N: The largest base force of the contact-free run after the observer's start [N].
        margin: The factor on it (the joints' ``threshold_margin``) [-].
    """
    on = margin * floor_N
    if on <= detector.on_N:
        return detector
    return detector.model_copy(update={"on_N": on, "off_N": on * detector.off_N / detector.on_N})


def contact_thresholds(
    config: ContactScenarioConfig, show_progress: bool = False, check_probes: bool = True
) -> tuple[RobotModel, FloatArray, ContactDetectorConfig]:
    """The robot as the estimator knows it, the link search's thresholds, the detector's.

    From the contact-free run (and the calibration sweep's friction when asked for): each
    joint's threshold (`calibrate_joint_thresholds`) and the detector's (`calibrated_detector`).

    Args:
        config: The scenario.
        show_progress: Show a progress bar.
        check_probes: Check that the scenario's probes touch their links (a sweep, which puts
            its own probes on the robot's meshes, skips its scenario's default one).

    Raises:
        InvalidParameterError: If the robot is on a stand.
    """
    if config.sim.fixed_base:
        raise InvalidParameterError(
            "a contact scenario needs the robot standing on its soles",
            hint="set sim.fixed_base to false",
        )
    robot = config.robot.load_believed(False, 0.0)
    meshes = LinkMeshes(robot)
    for probe in config.all_probes if check_probes else ():
        check_probe_point(robot, probe, meshes)
    _, calibration = _monitored_run(
        config,
        robot,
        config.contact_free_s,
        (),
        np.full(robot.n_joints, np.inf),
        None,
        show_progress,
        "contact-free run",
        False,
    )
    friction = identified_friction(config, robot) if config.friction_from_calibration else None
    thresholds, detector = contact_free_calibration(
        robot,
        np.array(calibration.residuals),
        np.array([e.time_s for e in calibration.estimates]),
        config.estimator,
        friction,
    )
    return robot, thresholds, detector


OBSERVER_START_S = 0.1
"""The observer's own start, left out of a contact-free run's calibration [s]."""


def contact_free_calibration(
    robot: RobotModel,
    residuals: FloatArray,
    times: FloatArray,
    settings: ContactEstimatorConfig,
    friction_Nm: FloatArray | None = None,
) -> tuple[FloatArray, ContactDetectorConfig]:
    """The link search's thresholds and the detector's from a contact-free run's residuals.

    Args:
        robot: The robot model.
        residuals: (readings x nv) the observer's residual, all rows.
        times: Each reading's time [s].
        settings: The estimator's margin, floor and detector.
        friction_Nm: Each joint's identified Coulomb friction [N·m] (None: none).

    Returns:
        Each joint's threshold (`calibrate_joint_thresholds`) and the detector
        (`calibrated_detector`).
    """
    # The observer's first 0.1 s is its own start, not the robot's noise.
    settled = np.asarray(times) > OBSERVER_START_S
    thresholds = calibrate_joint_thresholds(
        residuals[settled, robot.base_dofs :],
        settings.threshold_margin,
        settings.threshold_floor_Nm,
        friction_Nm,
    )
    floor = float(np.linalg.norm(residuals[settled, :3], axis=1).max()) if settled.any() else 0.0
    return thresholds, calibrated_detector(settings.detector, floor, settings.threshold_margin)


def probed_run(
    config: ContactScenarioConfig,
    robot: RobotModel,
    thresholds: FloatArray,
    meshes: LinkMeshes,
    show_progress: bool = False,
    detector: ContactDetectorConfig | None = None,
) -> tuple[Any, ContactMonitor]:
    """The robot standing with ``config.probe`` on it, the estimator on every reading.

    ``detector`` replaces the configured detector's thresholds (`contact_thresholds`'s).
    """
    if detector is not None:
        estimator = config.estimator.model_copy(update={"detector": detector})
        config = config.model_copy(update={"estimator": estimator})
    return _monitored_run(
        config,
        robot,
        config.duration_s,
        config.all_probes,
        thresholds,
        meshes,
        show_progress,
        "contact",
        True,
    )


def probed_figures(
    config: ContactScenarioConfig, robot: RobotModel, run: Any, monitor: ContactMonitor
) -> tuple[dict[str, Any], list[ProbeTruth]]:
    """A probed run's figures, and each probe's truth in the estimator's world."""
    estimates = monitor.estimates
    times = np.array([e.time_s for e in estimates])
    # The estimator's world is set on the floor between the soles, the simulator's elsewhere:
    # the truth is compared in the estimator's.
    world_offset = run.truth[0, 1:4] - estimates[0].q[:3]
    probes = [d for d in run.plant.scene.devices if isinstance(d, ContactProbe)]
    truths = []
    for probe in probes:
        force, point = contact_truth(run, probe.config.name, times)
        truths.append(ProbeTruth(probe.config.name, probe.link, force, point - world_offset))
    truths += device_contact_truths(run, robot, times, [e.q for e in estimates])
    return contact_figures(config, robot, truths, estimates), truths


def device_contact_truths(
    run: Any, robot: RobotModel, times: FloatArray, configurations: list[FloatArray]
) -> list[ProbeTruth]:
    """Where the worn devices push the robot: per robot link the sum of their straps' forces.

    The point is the mean of the link's anchors, placed by the estimator's configuration (the
    truth logs the forces, not the anchors' places; the base state is millimetres off).

    Args:
        run: The run the devices were worn in (their truth logged).
        robot: The robot model.
        times: The readings' times [s].
        configurations: The estimator's configuration at each reading.
    """
    times = np.asarray(times, dtype=float)
    truth = run.device_truth
    columns = list(run.device_columns)
    rows = np.clip(np.searchsorted(truth[:, 0], times), 0, truth.shape[0] - 1)
    devices = run.plant.scene.devices
    # Each contact's supported hold, link, force and point in the link.
    contacts: list[tuple[NDArray[np.bool_], str, FloatArray, FloatArray]] = []
    for device in devices:
        prefix = device_truth_prefix(device, devices)
        by_link = _anchors_by_link(device)
        if not by_link:
            continue
        held = supported_readings(device, prefix, truth, columns, rows)
        for link, anchors in by_link.items():
            force = np.zeros((times.size, 3))
            for stem, _ in anchors:
                index = np.array([columns.index(f"{prefix}{stem}_f{a}_N") for a in "xyz"])
                force += truth[np.ix_(rows, index)]
            contacts.append((held, link, force, np.mean([p for _, p in anchors], axis=0)))
    # Each estimate's configuration placed once for every link.
    model, data = robot.pinocchio, robot.create_data()
    frames = [robot.frame_id(link) for _, link, _, _ in contacts]
    points = np.empty((len(contacts), times.size, 3))
    for k, q in enumerate(configurations):
        pin.framesForwardKinematics(model, data, q)
        for c, (frame, (_, _, _, local)) in enumerate(zip(frames, contacts, strict=True)):
            points[c, k] = data.oMf[frame].act(local)
    return [
        ProbeTruth(f"device_{link}", link, force, points[c], held)
        for c, (held, link, force, _) in enumerate(contacts)
    ]


SUPPORTED_PRESSURE_SHARE = 0.9
"""A pneumatic device supports once its pressure is this share of its target [-]."""


def supported_readings(
    device: Any, prefix: str, truth: FloatArray, columns: list[str], rows: NDArray[np.int_]
) -> NDArray[np.bool_]:
    """The readings (truth ``rows``) of a worn device's supported hold.

    A device that logs its pressure supports while the pressure is at least
    `SUPPORTED_PRESSURE_SHARE` of its target (the fill and the vent are not the hold); one with
    a switch schedule, while it is on; any other, always.

    Args:
        device: The device.
        prefix: Its columns' prefix in the plant's device log (`device_truth_prefix`).
        truth: The plant's device log.
        columns: Its columns.
        rows: The log's row of each reading.
    """
    config = getattr(device, "config", None)
    target = getattr(config, "target_pressure_MPa", None)
    name = f"{prefix}pressure_MPa"
    if target is not None and name in columns:
        return np.asarray(truth[rows, columns.index(name)] >= SUPPORTED_PRESSURE_SHARE * target)
    schedule = getattr(config, "schedule", None)
    if schedule is not None:
        return np.array([schedule.is_on(float(t)) for t in truth[rows, 0]])
    return np.ones(rows.size, dtype=bool)


def write_contact_table(
    path: Path, estimates: list[ContactEstimate], truths: list[ProbeTruth], on_N: float
) -> None:
    """Write ``contact.csv``.

    Per reading the base force and the detection; per probe its truth and the estimated
    contact paired with it (NaN where none is).
    """
    times = np.array([e.time_s for e in estimates])
    columns = ["time_s", *(f"force_{a}_N" for a in "xyz"), "in_contact"]
    blocks = [
        times[:, None],
        np.array([e.force_N for e in estimates]),
        np.array([e.in_contact for e in estimates], dtype=float)[:, None],
    ]
    for i, truth in enumerate(truths):
        paired = np.full((len(estimates), 6), np.nan)
        for k, estimate in enumerate(estimates):
            c = match_contacts(estimate, truths, k, on_N).get(i)
            if c is not None:
                contact = estimate.contacts[c]
                paired[k] = np.concatenate([contact.force_N, contact.point_m])
        n = truth.name
        columns += [
            *(f"{n}_true_force_{a}_N" for a in "xyz"),
            *(f"{n}_true_point_{a}_m" for a in "xyz"),
            *(f"{n}_force_{a}_N" for a in "xyz"),
            *(f"{n}_point_{a}_m" for a in "xyz"),
        ]
        blocks += [truth.force_N, truth.point_m, paired]
    write_timeseries_csv(path, columns, np.column_stack(blocks))


def contact_scenario_run(
    config: ContactScenarioConfig, show_progress: bool = False
) -> tuple[RobotModel, FloatArray, Any, ContactMonitor]:
    """The contact-free run, the thresholds from it, and the probed run with its monitor."""
    robot, thresholds, detector = contact_thresholds(config, show_progress)
    meshes = LinkMeshes(robot)
    run, monitor = probed_run(config, robot, thresholds, meshes, show_progress, detector)
    return robot, thresholds, run, monitor


def run_contact(
    config: ContactScenarioConfig,
    out: Path,
    *,
    overwrite: bool = False,
    show_progress: bool = True,
) -> dict[str, Any]:
    """Run a contact scenario into the run directory ``out``.

    Writes ``config.yaml``, ``contact.csv`` (`write_contact_table`), ``thresholds.csv``,
    ``summary.json``, ``force.png``, ``where.png`` and ``render.png`` (`render_contacts`, where
    a GL backend is found; ``summary.json``'s ``render`` says which or why not).

    Returns:
        The content of ``summary.json``.
    """
    from exobench.experiments.contact_plots import plot_contact_force, plot_contact_where
    from exobench.experiments.contact_render import render_contacts

    with run_directory(out, overwrite) as folder:
        robot, thresholds, run, monitor = contact_scenario_run(config, show_progress)
        estimates = monitor.estimates
        times = np.array([e.time_s for e in estimates])
        on_N = config.estimator.detector.on_N
        figures, truths = probed_figures(config, robot, run, monitor)
        summary = {
            "probe": truths[0].name if truths else None,
            "link": truths[0].link if truths else None,
            "motion": config.motion,
            "duration_s": config.duration_s,
            "fell": run.fall().fell,
            **figures,
        }
        attachments = device_attachments(run.plant.scene.devices)
        observability = (
            device_observability(
                robot,
                attachments,
                truths,
                times,
                [e.q for e in estimates],
                residual_weights(config.estimator.multi, thresholds),
            )
            if attachments
            else None
        )
        if observability is not None:
            summary["device_observability"] = observability
        write_resolved_config(folder / "config.yaml", config)
        write_contact_table(folder / "contact.csv", estimates, truths, on_N)
        lines = ["joint,threshold_Nm"] + [
            f"{name},{value:.6g}" for name, value in zip(robot.joint_names, thresholds, strict=True)
        ]
        (folder / "thresholds.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        plot_contact_force(folder / "force.png", times, estimates, truths, on_N)
        k = busiest_reading(estimates, truths, on_N)
        plot_contact_where(folder / "where.png", robot, estimates, truths, k)
        if k is not None and config.render:
            offset = run.truth[0, 1:4] - estimates[0].q[:3]
            shot = render_contacts(
                folder / "render.png",
                run.plant.scene.spec,
                monitor.postures[k],
                estimates[k],
                truths,
                k,
                offset,
                on_N,
            )
            summary["render"] = SnapshotFigures.of(shot).as_json()
        write_json(folder / "summary.json", summary)
    return summary
