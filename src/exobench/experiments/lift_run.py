"""`exobench run CONFIG`: the robot reproduces the lift with a device, under a chosen tracker.

The controller sees only the robot's sensors; the device and its switch schedule belong to the
world. The run records what the sensors reported, the controller's state (``x``, ``τ̂_ast``,
``f(x)``), the device's ground truth, and summarizes how well the motion was reproduced.
"""

from __future__ import annotations

import gc
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field
from threadpoolctl import threadpool_limits

from exobench.control.path_command import PathCommand
from exobench.control.torque_tracking import TorqueTrackingConfig, TorqueTrackingController
from exobench.control.vector_field import VectorFieldTracker, VectorFieldTrackerConfig
from exobench.devices import DeviceConfig, PneumaticLumbarConfig, build_device
from exobench.devices.base import SimulatedDevice
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.errors import RobotModelError
from exobench.estimation.assist_observer import AssistTorqueObserver, Initialization
from exobench.experiments.progress import progress_bar
from exobench.experiments.robot_config import RobotConfig
from exobench.experiments.run_outputs import record_snapshot, write_run_tables
from exobench.experiments.sensor_table import sensor_columns, sensor_row
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json
from exobench.io.timeseries import write_timeseries_csv
from exobench.motion.lift import LiftMotionConfig, lift_trajectory
from exobench.motion.path import JointPath
from exobench.motion.path_table import PathTable
from exobench.motion.phases import MOVING, find_phases
from exobench.motion.reference import (
    inverse_dynamics_reference,
    joint_inertia_along_path,
    pendulum_reference,
)
from exobench.motion.trajectory import JointTrajectory
from exobench.motion.vector_field import VectorField, VectorFieldConfig
from exobench.robot.model import RobotModel
from exobench.sim.config import SimConfig
from exobench.sim.fall_detection import detect_fall
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene
from exobench.sim.snapshot import SnapshotResult, render_snapshot, scene_xml

CONTROLLER_COLUMNS = ("time_s", "x", "x_rate_per_s", "assist_estimate_Nm", "reference_Nm")


def default_lift_device() -> PneumaticLumbarConfig:
    """The pneumatic device switched on at 2 s and off at 12 s (the default scenario)."""
    events = (SwitchEvent(time_s=2.0, active=True), SwitchEvent(time_s=12.0, active=False))
    return PneumaticLumbarConfig(schedule=SwitchSchedule(events=events))


class ObserverConfig(StrictConfig):
    """The assist-torque observer.

    Attributes:
        gain_per_s: ``K`` [1/s].
        initialization: ``zero`` or the thesis's ``offset`` (``τ̂(0) = f(x(0))``).
        momentum: Use the joint's momentum ``m(x) θ̇`` (false: quasi-static low-pass).
    """

    gain_per_s: float = Field(default=20.0, gt=0, le=500)
    initialization: Initialization = "zero"
    momentum: bool = True


class VectorFieldControllerConfig(StrictConfig):
    """The Chapter 5 tracker over the lift–hold–lower sequence.

    Attributes:
        type: ``vector-field``.
        field: The vector field.
        tracker: Rate shaping.
    """

    type: Literal["vector-field"] = "vector-field"
    field: VectorFieldConfig = VectorFieldConfig()
    tracker: VectorFieldTrackerConfig = VectorFieldTrackerConfig()


class TorqueTrackingControllerConfig(StrictConfig):
    """The Chapter 4 tracker over the lift alone.

    Attributes:
        type: ``torque-tracking``.
        gains: Its gains.
    """

    type: Literal["torque-tracking"] = "torque-tracking"
    gains: TorqueTrackingConfig = TorqueTrackingConfig()


ControllerConfig = Annotated[
    VectorFieldControllerConfig | TorqueTrackingControllerConfig, Field(discriminator="type")
]


class LiftRunConfig(StrictConfig):
    """One scenario: robot, loads, device and schedule, motion, controller.

    Attributes:
        duration_s: Simulated time [s].
        controller: ``vector-field`` (default) or ``torque-tracking``.
        motion: The built-in lift.
        reference: Model of ``f(x)``: ``inverse-dynamics`` rows or the thesis's ``pendulum``.
        observer: The assist-torque observer.
        load_kg_per_wrist: Mass at each wrist [kg] (known to the controller's model).
        device: The device worn (unknown to the controller); null for none.
        robot: The robot.
        sim: The simulated world.
        render: Render the posture strip and a snapshot.
    """

    duration_s: float = Field(default=20.0, gt=0, le=600)
    controller: ControllerConfig = VectorFieldControllerConfig()
    motion: LiftMotionConfig = LiftMotionConfig()
    reference: Literal["inverse-dynamics", "pendulum"] = "inverse-dynamics"
    observer: ObserverConfig = ObserverConfig()
    load_kg_per_wrist: float = Field(default=2.0, ge=0, le=20)
    device: DeviceConfig | None = Field(default_factory=default_lift_device)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    render: bool = True


class LiftSetup:
    """The controller side of a run, built from the config: path, references, controller.

    Args:
        robot: The robot model (loads included).
        config: The scenario.
    """

    def __init__(self, robot: RobotModel, config: LiftRunConfig) -> None:
        self.robot = robot
        joint = robot.description.waist_pitch_joint
        if joint is None:
            raise RobotModelError(f"{robot.description.name} names no waist pitch joint")
        self.joint = joint
        self.joint_index = robot.joint_index(joint)
        trajectory = lift_trajectory(robot, config.motion)
        if config.controller.type == "torque-tracking":
            trajectory = _phase(trajectory, "lift")
        self.trajectory = trajectory
        self.path = JointPath(trajectory)
        if config.reference == "pendulum":
            self.reference = pendulum_reference(robot, self.path, joint)
        else:
            self.reference = inverse_dynamics_reference(robot, self.path, (joint,))
        inertia = joint_inertia_along_path(robot, self.path, joint)
        self.start = config.motion.bent.solve(robot)
        self.command = PathCommand(self.path, robot.joint_names, self.start.joint_positions)
        period = config.sim.control_period_s
        self.observer = AssistTorqueObserver(
            self.reference,
            inertia if config.observer.momentum else None,
            config.observer.gain_per_s,
            period,
            config.observer.initialization,
        )
        lift_end = self.path.phases[0][2] if self.path.phases else 1.0
        self.lift_end_x = float(lift_end)
        self.field: VectorField | None = None
        self.controller: VectorFieldTracker | TorqueTrackingController
        if isinstance(config.controller, VectorFieldControllerConfig):
            self.field = VectorField(
                self.reference.x_grid, self.reference.values[:, 0], config.controller.field
            )
            self.controller = VectorFieldTracker(
                self.command,
                self.field,
                self.observer,
                self.joint_index,
                period,
                config.controller.tracker,
            )
        else:
            self.controller = TorqueTrackingController(
                self.command, self.reference, self.joint_index, period, config.controller.gains
            )


def _phase(trajectory: JointTrajectory, name: str) -> JointTrajectory:
    """The part of a trajectory inside one of its phases."""
    start, end = next((t0, t1) for n, t0, t1 in trajectory.phases if n == name)
    keep = (trajectory.times_s >= start - 1e-9) & (trajectory.times_s <= end + 1e-9)
    return JointTrajectory(
        trajectory.times_s[keep], trajectory.joint_names, trajectory.positions_rad[keep]
    )


@dataclass
class LiftRecording:
    """What a lift run recorded.

    Attributes:
        plant: The plant after the run (scene, truth logs).
        series: Sensor readings, one row per control period (`sensor_columns`).
        controller_log: Rows of `CONTROLLER_COLUMNS`.
        postures: (time, x, MuJoCo qpos) every 20 control periods.
        step_us: Duration of each control step [µs].
        wall_s: Wall time of the loop [s].
    """

    plant: MujocoPlant
    series: np.ndarray
    controller_log: np.ndarray
    postures: list[tuple[float, float, np.ndarray]]
    step_us: list[float]
    wall_s: float


def simulate_lift(
    setup: LiftSetup,
    config: LiftRunConfig,
    devices: list[SimulatedDevice],
    show_progress: bool = True,
    label: str = "run",
) -> LiftRecording:
    """Run the scenario's control loop in the simulated world.

    Args:
        setup: The controller side.
        config: The scenario.
        devices: The devices the robot wears.
        show_progress: Show a progress bar.
        label: Label of the progress bar.

    Returns:
        The recording.
    """
    scene = build_scene(setup.robot, config.sim, devices)
    plant = MujocoPlant(scene, setup.start.q)
    controller = setup.controller
    sensors = plant.read()
    if isinstance(controller, VectorFieldTracker):
        controller.reset(sensors, 0.0)
    else:
        controller.reset(0.0)
        setup.observer.reset(0.0, float(sensors.joint_torques_Nm[setup.joint_index]), 0.0)
    steps = round(config.duration_s / config.sim.control_period_s)
    rows, state, postures, step_us = [], [], [], []
    j = setup.joint_index
    # As a real-time loop would: no collector pauses inside the control steps, and no OpenMP
    # thread team (pykdtree's) waking up for single-point queries, which costs milliseconds
    # now and then on a busy machine.
    gc.collect()
    gc.freeze()
    start = time.perf_counter()
    try:
        with (
            threadpool_limits(limits=1, user_api="openmp"),
            progress_bar(label, steps, enabled=show_progress) as advance,
        ):
            for k in range(steps):
                rows.append(sensor_row(sensors))
                tick = time.perf_counter()
                command = controller.step(sensors)
                if isinstance(controller, TorqueTrackingController):
                    setup.observer.step(
                        controller.x,
                        float(sensors.joint_torques_Nm[j]),
                        float(sensors.joint_velocities_rad_s[j]),
                    )
                step_us.append((time.perf_counter() - tick) * 1e6)
                x = controller.x
                state.append(
                    np.array(
                        (
                            sensors.time_s,
                            x,
                            controller.x_rate,
                            setup.observer.estimate_Nm,
                            setup.reference.scalar(x)[0],
                        )
                    )
                )
                plant.command(command)
                sensors = plant.read()
                if k % 20 == 0:
                    postures.append((sensors.time_s, x, plant.data.qpos.copy()))
                advance()
    finally:
        gc.unfreeze()
    wall_s = time.perf_counter() - start
    rows.append(sensor_row(sensors))
    return LiftRecording(plant, np.vstack(rows), np.array(state), postures, step_us, wall_s)


def run_lift(
    config: LiftRunConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the scenario and write its run directory.

    Args:
        config: The scenario.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show a progress bar on stderr.

    Returns:
        The summary (also written as ``summary.json``).
    """
    robot = config.robot.load(config.sim.fixed_base, config.load_kg_per_wrist)
    setup = LiftSetup(robot, config)
    devices = [build_device(robot, config.device)] if config.device is not None else []
    with run_directory(out, overwrite) as partial:
        record = simulate_lift(setup, config, devices, show_progress)
        plant, series, controller_log = record.plant, record.series, record.controller_log
        truth = plant.truth.as_array()
        device_truth = plant.device_truth.as_array()
        summary = lift_summary(
            robot,
            setup,
            config,
            series,
            controller_log,
            truth,
            plant.device_truth.columns,
            device_truth,
        )
        summary["mujoco_warnings"] = plant.warning_count()
        summary["wall_time_s"] = record.wall_s
        summary["realtime_factor"] = config.duration_s / record.wall_s
        summary["control_step_us_median"] = float(np.median(record.step_us))
        summary["control_step_us_p99"] = float(np.percentile(record.step_us, 99))

        write_run_tables(partial, config, robot, series, truth)
        write_timeseries_csv(partial / "controller.csv", CONTROLLER_COLUMNS, controller_log)
        if devices:
            write_timeseries_csv(
                partial / "device_truth.csv", plant.device_truth.columns, device_truth
            )
        setup.trajectory.save(partial / "motion.csv")
        plot_run(partial / "run.png", robot, setup, series, controller_log, plant, device_truth)
        plot_interaction_plane(partial / "xtau.png", setup, controller_log)
        if config.render:
            chosen = strip_postures(record.postures, setup.lift_end_x, setup.path)
            shot = render_strip(plant, chosen, partial / "strip.png")
            record_snapshot(summary, shot)
            summary["strip_times_s"] = [round(t, 2) for t, _, _ in chosen]
        write_json(partial / "summary.json", summary)
    return summary


def render_strip(
    plant: MujocoPlant, chosen: list[tuple[float, float, np.ndarray]], path: Path
) -> SnapshotResult:
    """Render postures side by side, seen from the robot's right."""
    return render_snapshot(
        scene_xml(plant.scene.spec),
        np.array([q for _, _, q in chosen]),
        path,
        width=320,
        height=420,
        azimuth_deg=90.0,
        elevation_deg=-10.0,
        distance_m=2.6,
        lookat_m=(0.0, 0.0, 0.65),
    )


def strip_postures(
    postures: list[tuple[float, float, np.ndarray]], lift_end_x: float, path: JointPath
) -> list[tuple[float, float, np.ndarray]]:
    """Postures for a strip like the thesis's Fig. 5.4: start, lift, top, lowering, end."""
    marks = [0.0, 0.35 * lift_end_x, 0.7 * lift_end_x, lift_end_x]
    if path.phases:
        hold_end = path.phases[1][2]
        marks += [hold_end + f * (1.0 - hold_end) for f in (0.35, 0.7, 1.0)]
    chosen: list[tuple[float, float, np.ndarray]] = []
    for mark in marks:
        found = next((p for p in postures if p[1] >= mark - 1e-6), None)
        if found is not None and (not chosen or found[0] > chosen[-1][0]):
            chosen.append(found)
    return chosen or postures[:1]


def max_reversal(x: np.ndarray) -> float:
    """Largest drop of ``x`` below its running maximum [-]."""
    return float((np.maximum.accumulate(x) - x).max()) if x.size else 0.0


def lift_summary(
    robot: RobotModel,
    setup: LiftSetup,
    config: LiftRunConfig,
    series: np.ndarray,
    controller_log: np.ndarray,
    truth: np.ndarray,
    device_columns: tuple[str, ...],
    device_truth: np.ndarray,
) -> dict[str, Any]:
    """The figures of a lift run (see `LiftRunConfig`)."""
    columns = sensor_columns(robot)
    times, x = controller_log[:, 0], controller_log[:, 1]
    fall = detect_fall(truth)
    lift_rows = setup.reference.x_grid <= setup.lift_end_x + 1e-9
    peak_need = float(np.abs(setup.reference.values[lift_rows, 0]).max())
    waist = series[:-1, columns.index(f"jointTorques_{setup.joint}_Nm")]
    summary: dict[str, Any] = {
        "robot": robot.description.name,
        "controller": config.controller.type,
        "device": None if config.device is None else config.device.type,
        "load_kg_per_wrist": config.load_kg_per_wrist,
        "duration_s": config.duration_s,
        "fell": fall.fell,
        "fall_time_s": fall.time_s,
        "fall_reason": fall.reason,
        "x_final": float(x[-1]),
        "x_max": float(x.max()),
        "x_max_reversal": max_reversal(x),
        "lift_end_x": setup.lift_end_x,
        "waist_torque_peak_without_device_Nm": peak_need,
    }
    moving = np.flatnonzero(x > MOVING)
    lift = find_phases(times, x, setup.lift_end_x, None).get("lift")
    if lift is not None:
        summary["lift_start_s"], summary["lift_end_s"] = lift
        rising = (times >= lift[0]) & (times <= lift[1])
        summary["waist_torque_max_during_lift_Nm"] = float(np.abs(waist[rising]).max())
    else:
        summary["lift_start_s"] = None
        summary["lift_end_s"] = None
        summary["waist_torque_max_during_lift_Nm"] = None
    # Tracking: the reading at t_k against θ(x) commanded at t_{k-1}.
    path_index = robot.joint_indices(list(setup.path.joint_names))
    q = series[1:-1, [columns.index(f"jointAngles_{robot.joint_names[i]}_rad") for i in path_index]]
    wanted = setup.path.position(x[:-1])
    errors = np.degrees(q - wanted)
    after = slice(int(moving[0]), None) if moving.size else slice(0, 0)
    summary["tracking_rms_deg"] = (
        float(np.sqrt(np.mean(errors[after] ** 2))) if moving.size else None
    )
    column = f"device_tau_{setup.joint}_Nm"
    if device_columns and column in device_columns and moving.size:
        t_truth = device_truth[:, 0]
        truth_at = np.interp(times, t_truth, device_truth[:, device_columns.index(column)])
        window = slice(int(moving[0]), None)
        error = controller_log[window, 3] - truth_at[window]
        peak = float(np.abs(truth_at[window]).max())
        summary["observer_rms_error_Nm"] = float(np.sqrt(np.mean(error**2)))
        summary["observer_rms_error_pct"] = 100.0 * summary["observer_rms_error_Nm"] / peak
        summary["device_waist_torque_peak_truth_Nm"] = peak
    else:
        summary["observer_rms_error_pct"] = None
    return summary


def plot_run(
    path: Path,
    robot: RobotModel,
    setup: LiftSetup,
    series: np.ndarray,
    controller_log: np.ndarray,
    plant: MujocoPlant,
    device_truth: np.ndarray,
) -> None:
    """``x(t)``, the waist motor torque, and ``τ̂_ast`` against the truth and ``f(x)``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = sensor_columns(robot)
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 8.5), sharex=True)
    t = controller_log[:, 0]
    axes[0].plot(t, controller_log[:, 1], label="x")
    for name, start, end in setup.path.phases:
        axes[0].axhspan(start, end, alpha=0.08, color={"lift": "g", "hold": "b"}.get(name, "r"))
    axes[0].set_ylabel("path parameter x [-]")
    axes[0].set_ylim(-0.05, 1.05)
    axes[0].set_title(f"{robot.description.name}: lift with {type(setup.controller).__name__}")
    axes[1].plot(series[:, 0], series[:, columns.index(f"jointTorques_{setup.joint}_Nm")])
    axes[1].set_ylabel(f"{setup.joint} motor torque [N·m]\n(+ = bending forward)")
    axes[2].plot(t, controller_log[:, 4], label="f(x): needed without device")
    axes[2].plot(t, controller_log[:, 3], label="τ̂_ast: observer")
    column = f"device_tau_{setup.joint}_Nm"
    if column in plant.device_truth.columns:
        axes[2].plot(
            device_truth[:, 0],
            device_truth[:, plant.device_truth.columns.index(column)],
            ls="--",
            label="device on the joint (truth)",
        )
    axes[2].set_ylabel(f"{setup.joint} torque [N·m]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(loc="lower right")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_interaction_plane(path: Path, setup: LiftSetup, controller_log: np.ndarray) -> None:
    """The x–τ plane: ``f_trg(x)``, the state ``(x, τ̂_ast)`` over time, and the vector field."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reference: PathTable = setup.reference
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    field = setup.field
    lo, hi = float(reference.values.min()), float(reference.values.max())
    margin = 0.25 * (hi - lo)
    if field is not None:
        xs = np.linspace(0.0, 1.0, 25)
        taus = np.linspace(lo - margin, hi + margin, 17)
        u = np.zeros((taus.size, xs.size))
        v = np.zeros_like(u)
        for a, tau in enumerate(taus):
            for b, xv in enumerate(xs):
                vector = field.at(float(xv), float(tau))
                u[a, b], v[a, b] = vector.x_rate, vector.eta_rate * field.span
        ax.quiver(xs, taus, u, v, color="0.6", angles="xy", width=0.003)
    ax.plot(reference.x_grid, reference.values[:, 0], lw=2, label="f_trg(x) (no device)")
    ax.plot(controller_log[:, 1], controller_log[:, 3], lw=1.2, label="state (x, τ̂_ast)")
    ax.set_xlabel("path parameter x [-]")
    ax.set_ylabel(f"{setup.joint} torque [N·m] (+ = bending forward)")
    ax.set_ylim(lo - margin, hi + margin)
    ax.legend(loc="lower center")
    ax.set_title("x–τ interaction plane (cf. thesis Figs. 5.2, 5.5)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
