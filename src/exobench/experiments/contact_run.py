"""`exobench contact`: a probe touches the standing robot, the estimator finds it, both compared.

Two runs in the simulated world: first the robot stands untouched for ``calibration_s`` (the
contact-free run the link search's per-joint thresholds are calibrated from,
`calibrate_joint_thresholds`), then it stands with the probe on it while the `ContactEstimator`
runs on every reading. The probe's truth (force and point, every physics step) gives the
figures: the detection's latency (from the first instant the true force exceeds the detector's
on-threshold), the time detected without a true contact (the release after one aside), the
release's latency, the force's error, the share of the contact time the link is right, and the
contact point's error.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field, field_validator

from exobench.devices.contact_probe import ContactProbe, ContactProbeConfig, ForcePoint
from exobench.errors import InvalidParameterError, format_choices
from exobench.estimation.contact.contact_estimator import (
    ContactEstimate,
    ContactEstimator,
    ContactEstimatorConfig,
)
from exobench.estimation.contact.contact_link import calibrate_joint_thresholds
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.experiments.contact_monitor import ContactMonitor
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.io.timeseries import write_timeseries_csv
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig

FloatArray = NDArray[np.float64]

THESIS_ELBOW_PULL = ContactProbeConfig(
    name="probe",
    link="L_ELBOW_P_S",
    point_in_link_m=(-0.0098, 0.0410, -0.1017),  # on the forearm's outer face, 10 cm down
    direction=(0.3, 1.0, -0.2),
    profile=(
        ForcePoint(time_s=0.0, force_N=0.0),
        ForcePoint(time_s=1.0, force_N=0.0),
        ForcePoint(time_s=1.1, force_N=25.0),
        ForcePoint(time_s=2.5, force_N=25.0),
        ForcePoint(time_s=2.6, force_N=0.0),
    ),
)
"""The thesis's case: 25 N on the left elbow in a fixed direction, held 1.4 s."""


class ContactScenarioConfig(StrictConfig):
    """A contact scenario.

    Attributes:
        duration_s: Length of the probed run [s].
        calibration_s: Length of the contact-free run the thresholds come from [s].
        probe: What touches the robot (one probe: several at once are not estimated yet).
        friction_from_calibration: Sweep the joints on a stand first (`exobench calibrate`)
            and raise each joint's threshold to its identified Coulomb friction plus the
            floor; the joints the sweep leaves alone (the fingers) take the largest identified.
        estimator: The estimator's settings.
        robot: The robot.
        sim: The simulated world (friction, noise, sensing).
    """

    duration_s: float = Field(default=3.5, gt=0.0, le=600.0)
    calibration_s: float = Field(default=1.5, ge=0.5, le=60.0)
    probe: ContactProbeConfig = THESIS_ELBOW_PULL
    friction_from_calibration: bool = False
    estimator: ContactEstimatorConfig = ContactEstimatorConfig(kind="pull")
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()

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


def _monitored_run(
    config: ContactScenarioConfig,
    believed: RobotModel,
    duration_s: float,
    probe: ContactProbeConfig | None,
    thresholds: FloatArray,
    meshes: LinkMeshes | None,
    show_progress: bool,
    label: str,
) -> tuple[Any, ContactMonitor]:
    base = Scenario.assemble(config.robot, config.sim, 0.0, None, duration_s, _standing)
    devices = (ContactProbe(base.robot, probe),) if probe is not None else ()
    scenario = Scenario(base.robot, base.sim, base.plan, duration_s, devices)
    # The estimator knows the robot as the controller does (the model error off the world's).
    estimator = ContactEstimator(believed, thresholds, config.estimator, meshes)
    monitor = ContactMonitor(estimator)
    run = run_scenario(scenario, (monitor,), label=label, show_progress=show_progress)
    return run, monitor


def contact_truth(run: Any, name: str, times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The probe's true force [N] and point [m] (world) at ``times``."""
    truth = run.device_truth
    columns = list(run.device_columns)
    rows = np.clip(np.searchsorted(truth[:, 0], times), 0, truth.shape[0] - 1)
    force = np.array([columns.index(f"{name}_f{a}_N") for a in "xyz"])
    point = np.array([columns.index(f"{name}_p{a}_m") for a in "xyz"])
    return truth[np.ix_(rows, force)], truth[np.ix_(rows, point)]


def contact_figures(
    config: ContactScenarioConfig,
    robot: RobotModel,
    probe_link: str,
    estimates: list[ContactEstimate],
    true_force: FloatArray,
    true_point: FloatArray,
    world_offset: FloatArray,
) -> dict[str, Any]:
    """The scenario's figures against the truth (`summary.json`'s)."""
    times = np.array([e.time_s for e in estimates])
    detected = np.array([e.in_contact for e in estimates])
    magnitude = np.linalg.norm(true_force, axis=1)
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
    both = touching & detected
    estimated = np.array([e.force_N for e in estimates])
    force_error = np.linalg.norm(estimated - true_force, axis=1)
    links = [e.link for e in estimates]
    # Links are compared as bodies: frames on one joint (a link and its sensor frames) are one.
    model = robot.pinocchio

    def body_of(link: str | None) -> int | None:
        return None if link is None else int(model.frames[robot.frame_id(link)].parentJoint)

    right = [body_of(links[k]) == body_of(probe_link) for k in np.flatnonzero(touching)]
    located = [(k, estimates[k].line, estimates[k].point) for k in np.flatnonzero(both)]
    point_errors = np.array(
        [
            np.linalg.norm(point.point_m - (true_point[k] - world_offset))
            for k, _, point in located
            if point is not None
        ]
    )
    line_errors = np.array(
        [
            line.distance_to(true_point[k] - world_offset)
            for k, line, _ in located
            if line is not None
        ]
    )
    found = sorted({link for link in links if link is not None})
    return {
        "detection_latency_s": latency,
        "false_positive_s": false_s,
        "release_latency_s": release,
        "missed_s": float(np.sum(touching & ~detected) * period),
        "force_error_N": float(np.median(force_error[both])) if both.any() else None,
        "force_error_max_N": float(np.max(force_error[both])) if both.any() else None,
        "link_accuracy": float(np.mean(right)) if right else None,
        "line_distance_median_m": float(np.median(line_errors)) if line_errors.size else None,
        "point_error_median_m": float(np.median(point_errors)) if point_errors.size else None,
        "point_found_share": float(len(point_errors) / both.sum()) if both.any() else None,
        "contacts": [
            {
                "probe": config.probe.name,
                "truth_link": probe_link,
                "links_found": found,
                "force_peak_N": float(magnitude.max()),
            }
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


def contact_thresholds(
    config: ContactScenarioConfig, show_progress: bool = False
) -> tuple[RobotModel, FloatArray]:
    """The robot as the estimator knows it, and the link search's thresholds for it.

    From the contact-free run (and the calibration sweep's friction when asked for).

    Raises:
        InvalidParameterError: If the robot is on a stand.
    """
    if config.sim.fixed_base:
        raise InvalidParameterError(
            "a contact scenario needs the robot standing on its soles",
            hint="set sim.fixed_base to false",
        )
    robot = config.robot.load_believed(False, 0.0)
    check_probe_point(robot, config.probe, LinkMeshes(robot))
    _, calibration = _monitored_run(
        config,
        robot,
        config.calibration_s,
        None,
        np.full(robot.n_joints, np.inf),
        None,
        show_progress,
        "contact-free run",
    )
    residuals = np.array(calibration.residuals)[:, robot.base_dofs :]
    times = np.array([e.time_s for e in calibration.estimates])
    friction = identified_friction(config, robot) if config.friction_from_calibration else None
    # The observer's first 0.1 s is its own start, not the robot's noise.
    thresholds = calibrate_joint_thresholds(
        residuals[times > 0.1],
        config.estimator.threshold_margin,
        config.estimator.threshold_floor_Nm,
        friction,
    )
    return robot, thresholds


def probed_run(
    config: ContactScenarioConfig,
    robot: RobotModel,
    thresholds: FloatArray,
    meshes: LinkMeshes,
    show_progress: bool = False,
) -> tuple[Any, ContactMonitor]:
    """The robot standing with ``config.probe`` on it, the estimator on every reading."""
    return _monitored_run(
        config, robot, config.duration_s, config.probe, thresholds, meshes, show_progress, "contact"
    )


def probed_figures(
    config: ContactScenarioConfig, robot: RobotModel, run: Any, monitor: ContactMonitor
) -> tuple[dict[str, Any], FloatArray, FloatArray, FloatArray]:
    """A probed run's figures, the probe's true force and point, and the worlds' offset."""
    estimates = monitor.estimates
    probe = next(d for d in run.plant.scene.devices if isinstance(d, ContactProbe))
    times = np.array([e.time_s for e in estimates])
    true_force, true_point = contact_truth(run, config.probe.name, times)
    # The estimator's world is set on the floor between the soles, the simulator's elsewhere:
    # the truth is compared in the estimator's.
    world_offset = run.truth[0, 1:4] - estimates[0].q[:3]
    figures = contact_figures(
        config, robot, probe.link, estimates, true_force, true_point, world_offset
    )
    return figures, true_force, true_point, world_offset


def contact_scenario_run(
    config: ContactScenarioConfig, show_progress: bool = False
) -> tuple[RobotModel, FloatArray, Any, ContactMonitor]:
    """The contact-free run, the thresholds from it, and the probed run with its monitor."""
    robot, thresholds = contact_thresholds(config, show_progress)
    run, monitor = probed_run(config, robot, thresholds, LinkMeshes(robot), show_progress)
    return robot, thresholds, run, monitor


def run_contact(
    config: ContactScenarioConfig,
    out: Path,
    *,
    overwrite: bool = False,
    show_progress: bool = True,
) -> dict[str, Any]:
    """Run a contact scenario into the run directory ``out``.

    Writes ``config.yaml``, ``contact.csv`` (per reading: estimated and true force, whether a
    contact is detected, the estimated and true point), ``thresholds.csv``, ``summary.json``,
    ``force.png`` and ``where.png``.

    Returns:
        The content of ``summary.json``.
    """
    from exobench.experiments.contact_plots import plot_contact_force, plot_contact_where

    with run_directory(out, overwrite) as folder:
        robot, thresholds, run, monitor = contact_scenario_run(config, show_progress)
        estimates = monitor.estimates
        times = np.array([e.time_s for e in estimates])
        figures, true_force, true_point, world_offset = probed_figures(config, robot, run, monitor)
        link = figures["contacts"][0]["truth_link"]
        true_point_here = true_point - world_offset  # in the estimator's world
        summary = {
            "probe": config.probe.name,
            "link": link,
            "duration_s": config.duration_s,
            "fell": run.fall().fell,
            **figures,
        }
        write_resolved_config(folder / "config.yaml", config)
        estimated_point = np.array(
            [e.point.point_m if e.point is not None else np.full(3, np.nan) for e in estimates]
        )
        table = np.column_stack(
            [
                times,
                np.array([e.force_N for e in estimates]),
                true_force,
                np.array([e.in_contact for e in estimates], dtype=float),
                estimated_point,
                true_point_here,
            ]
        )
        columns = [
            "time_s",
            *(f"force_{a}_N" for a in "xyz"),
            *(f"true_force_{a}_N" for a in "xyz"),
            "in_contact",
            *(f"point_{a}_m" for a in "xyz"),
            *(f"true_point_{a}_m" for a in "xyz"),
        ]
        write_timeseries_csv(folder / "contact.csv", columns, table)
        lines = ["joint,threshold_Nm"] + [
            f"{name},{value:.6g}" for name, value in zip(robot.joint_names, thresholds, strict=True)
        ]
        (folder / "thresholds.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        write_json(folder / "summary.json", summary)
        plot_contact_force(folder / "force.png", times, estimates, true_force, link)
        plot_contact_where(folder / "where.png", robot, estimates, true_force, true_point_here)
    return summary
