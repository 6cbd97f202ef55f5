"""`exobench sim hold`: the robot holds a posture wearing a device that is switched on and off.

The robot's servos hold the posture; the device's valve follows the scenario's schedule. Settled
on and off, the change of each servo torque is minus the change of the device's generalized force
on that joint (statics: ``τ_servo + τ_dev = g(q)`` at the waist and hips, whose rows carry no
contact force), which is what `hold_summary` reports and the tests check.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from exobench.devices import DeviceConfig, PneumaticLumbarConfig
from exobench.devices.config import IdealTorqueConfig
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.experiments.posture_recorder import PostureRecorder
from exobench.experiments.run_outputs import loop_figures, record_snapshot, write_scenario_run
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.experiments.stand import GRAVITY_M_S2
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json
from exobench.robot.model import RobotModel
from exobench.robot.posture import PostureConfig
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig
from exobench.sim.fall_detection import detect_fall
from exobench.sim.snapshot import render_snapshot, scene_xml

SETTLE_WINDOW_S = 1.0
"""Length of the windows over which settled values are averaged [s]."""

SETTLE_TIME_S = 3.0
"""Time after a switching before its window may start [s]."""


class HoldConfig(StrictConfig):
    """A posture held while wearing a device.

    Attributes:
        duration_s: Simulated time [s].
        posture: The posture held.
        load_kg_per_wrist: Mass held at each wrist [kg].
        device: The device worn (null: none).
        robot: The robot.
        sim: The simulated world.
        snapshot: Render a PNG of the robot wearing the device.
    """

    duration_s: float = Field(default=14.0, gt=0, le=3600)
    posture: PostureConfig = PostureConfig()
    load_kg_per_wrist: float = Field(default=2.0, ge=0, le=50)
    device: DeviceConfig | None = Field(default_factory=PneumaticLumbarConfig)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    snapshot: bool = True


def device_schedule(device: DeviceConfig | None) -> SwitchSchedule | None:
    """When the device acts: its valve schedule, or for an ideal source the span of its profile.

    An ideal source counts as switched on at the last zero point before its torque rises and
    off at the first zero point after that.
    """
    if device is None:
        return None
    if isinstance(device, IdealTorqueConfig):
        events = []
        on = False
        points = device.profile
        for point, following in zip(points, (*points[1:], None), strict=True):
            active = point.torque_Nm != 0.0 or (following is not None and following.torque_Nm != 0)
            if active != on:
                events.append(SwitchEvent(time_s=point.time_s, active=active))
                on = active
        return SwitchSchedule(events=tuple(events))
    return getattr(device, "schedule", None)


def settle_windows(
    schedule: SwitchSchedule | None, duration_s: float
) -> tuple[tuple[float, float] | None, tuple[float, float] | None]:
    """Windows over which the device is settled on, and settled off.

    On: the second before the first switch-off (or before the end). Off: the last second of the
    run if the device was switched off at least `SETTLE_TIME_S` before it, else the second before
    the first switch-on if that starts `SETTLE_TIME_S` after the start. Each window needs
    `SETTLE_TIME_S` after the last switching; None where no such window exists.

    Args:
        schedule: The device's schedule.
        duration_s: Length of the run [s].

    Returns:
        The (start, end) of the on window and of the off window [s].
    """
    if schedule is None or schedule.first(True) is None:
        return None, None
    t_on = schedule.first(True)
    assert t_on is not None
    t_off = next((e.time_s for e in schedule.events if not e.active and e.time_s > t_on), None)
    end_on = min(t_off if t_off is not None else duration_s, duration_s)
    on = (end_on - SETTLE_WINDOW_S, end_on) if end_on - t_on >= SETTLE_TIME_S else None
    off: tuple[float, float] | None = None
    if t_off is not None and duration_s - t_off >= SETTLE_TIME_S and not schedule.is_on(duration_s):
        off = (duration_s - SETTLE_WINDOW_S, duration_s)
    elif t_on >= SETTLE_WINDOW_S + SETTLE_TIME_S:
        # The run starts from the posture unloaded; give the robot time to settle first.
        off = (t_on - SETTLE_WINDOW_S, t_on)
    return on, off


def _window_mean(times: np.ndarray, values: np.ndarray, window: tuple[float, float]) -> float:
    mask = (times >= window[0]) & (times < window[1])
    return float(values[mask].mean())


def hold_scenario(config: HoldConfig) -> Scenario[FixedPlan]:
    """The scenario of a hold run: the loaded robot wearing the device holds a posture."""
    return Scenario.assemble(
        config.robot,
        config.sim,
        config.load_kg_per_wrist,
        config.device,
        config.duration_s,
        lambda robot: hold_posture(config.posture.solve(robot)),
    )


def run_hold(
    config: HoldConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the hold experiment and write its run directory.

    Args:
        config: The experiment.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show a progress bar on stderr.

    Returns:
        The summary (also written as ``summary.json``).
    """
    scenario = hold_scenario(config)
    robot = scenario.robot
    with run_directory(out, overwrite) as partial:
        # The snapshot shows the device at work: the end of the settled-on window.
        on_window, _ = settle_windows(device_schedule(config.device), config.duration_s)
        show_at = on_window[1] if on_window else config.duration_s
        shown_step = min(scenario.steps, round(show_at / config.sim.control_period_s)) - 1
        plant = scenario.build_plant()
        shown = PostureRecorder(plant, lambda k: k == shown_step)
        run = run_scenario(
            scenario, (shown,), plant=plant, label="sim hold", show_progress=show_progress
        )
        summary = hold_summary(
            robot, config, run.series, run.truth, run.device_columns, run.device_truth
        )
        summary |= loop_figures(run, config.duration_s)
        write_scenario_run(partial, config, robot, run)
        plot_hold(
            partial / "hold.png", robot, config, run.series, run.device_columns, run.device_truth
        )
        if config.snapshot:
            shown_qpos = shown.postures[0].qpos if shown.postures else plant.data.qpos
            # From behind and to the left, where the back frame and the muscles show.
            shot = render_snapshot(
                scene_xml(plant.scene.spec),
                shown_qpos,
                partial / "snapshot.png",
                azimuth_deg=45.0,
                elevation_deg=-18.0,
                distance_m=2.3,
                lookat_m=(0.0, 0.0, 0.6),
            )
            record_snapshot(summary, shot)
        write_json(partial / "summary.json", summary)
    return summary


def hold_summary(
    robot: RobotModel,
    config: HoldConfig,
    series: np.ndarray,
    truth: np.ndarray,
    device_columns: tuple[str, ...],
    device_truth: np.ndarray,
) -> dict[str, Any]:
    """The figures of a hold run.

    Args:
        robot: The robot model.
        config: The experiment.
        series: Sensor readings (`sensor_columns`).
        truth: Ground truth of the world (`TRUTH_COLUMNS`).
        device_columns: Columns of the device truth (empty without a device).
        device_truth: Device truth, one row per physics step.

    Returns:
        The summary.
    """
    columns = sensor_columns(robot)
    fall = detect_fall(truth)
    device_mass = getattr(getattr(config.device, "frame", None), "mass_kg", 0.0)
    summary: dict[str, Any] = {
        "robot": robot.description.name,
        "posture": config.posture.name,
        "posture_angles_rad": config.posture.values(),
        "device": None if config.device is None else config.device.type,
        "device_mass_kg": device_mass,
        "load_kg_per_wrist": config.load_kg_per_wrist,
        "duration_s": config.duration_s,
        "fell": fall.fell,
        "fall_time_s": fall.time_s,
        "fall_reason": fall.reason,
    }
    fz = series[:, [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]].sum(axis=1)
    last = series[:, 0] >= config.duration_s - SETTLE_WINDOW_S
    robot_weight = robot.total_mass_kg * GRAVITY_M_S2
    summary["robot_weight_N"] = robot_weight
    summary["device_weight_N"] = device_mass * GRAVITY_M_S2
    summary["foot_force_sum_last_1s_N"] = float(fz[last].mean())
    summary["foot_force_minus_robot_weight_N"] = float(fz[last].mean()) - robot_weight

    on, off = settle_windows(device_schedule(config.device), config.duration_s)
    summary["settled_on_window_s"] = on
    summary["settled_off_window_s"] = off
    joints = {"waist": robot.description.waist_pitch_joint}
    joints |= {f"hip_{side}": leg.hip for side, leg in robot.description.legs.items()}
    for key, joint in joints.items():
        if joint is None:
            continue
        servo = series[:, columns.index(f"jointTorques_{joint}_Nm")]
        if on is None or off is None or config.device is None:
            summary[f"{key}_servo_torque_change_Nm"] = None
            summary[f"device_{key}_torque_truth_Nm"] = None
            continue
        device = device_truth[:, device_columns.index(f"device_tau_{joint}_Nm")]
        actuator = device_truth[:, device_columns.index(f"device_actuator_tau_{joint}_Nm")]
        change = _window_mean(series[:, 0], servo, on) - _window_mean(series[:, 0], servo, off)
        truth_change = _window_mean(device_truth[:, 0], device, on) - _window_mean(
            device_truth[:, 0], device, off
        )
        summary[f"{key}_servo_torque_change_Nm"] = change
        summary[f"device_{key}_torque_truth_Nm"] = truth_change
        summary[f"device_{key}_actuator_torque_Nm"] = _window_mean(device_truth[:, 0], actuator, on)
        summary[f"{key}_static_check_error_pct"] = (
            100.0 * abs(change + truth_change) / abs(truth_change) if truth_change else None
        )
    if "pressure_MPa" in device_columns:
        summary["peak_pressure_MPa"] = float(
            device_truth[:, device_columns.index("pressure_MPa")].max()
        )
    for side in ("right", "left"):
        name = f"hinge_{side}_extension_torque_Nm"
        if name in device_columns:
            summary[f"peak_{name}"] = float(device_truth[:, device_columns.index(name)].max())
    return summary


def plot_hold(
    path: Path,
    robot: RobotModel,
    config: HoldConfig,
    series: np.ndarray,
    device_columns: tuple[str, ...],
    device_truth: np.ndarray,
) -> None:
    """Pressure, device torque and waist motor torque over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = sensor_columns(robot)
    waist = robot.description.waist_pitch_joint
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 8), sharex=True)
    title = f"{robot.description.name} holding '{config.posture.name}'"
    title += f", device: {config.device.type if config.device else 'none'}"
    axes[0].set_title(title)
    t_dev = device_truth[:, 0] if device_truth.size else np.zeros(0)
    if "pressure_MPa" in device_columns:
        axes[0].plot(t_dev, device_truth[:, device_columns.index("pressure_MPa")], label="pressure")
        axes[0].plot(
            t_dev,
            device_truth[:, device_columns.index("valve_open")] * 0.5,
            ls=":",
            label="valve open (0.5 = on)",
        )
        axes[0].set_ylabel("pressure [MPa]")
        axes[0].legend(loc="upper right")
    else:
        axes[0].text(0.5, 0.5, "no pneumatic device", ha="center", transform=axes[0].transAxes)
    for side in ("right", "left"):
        name = f"hinge_{side}_extension_torque_Nm"
        if name in device_columns:
            axes[1].plot(t_dev, device_truth[:, device_columns.index(name)], label=f"{side} hinge")
    if waist is not None and f"device_tau_{waist}_Nm" in device_columns:
        axes[1].plot(
            t_dev,
            -device_truth[:, device_columns.index(f"device_tau_{waist}_Nm")],
            label=f"on the robot's {waist} (truth)",
        )
    axes[1].set_ylabel("device torque [N·m]\n(+ = extension)")
    if axes[1].get_legend_handles_labels()[0]:
        axes[1].legend(loc="upper right")
    else:
        axes[1].text(0.5, 0.5, "no device", ha="center", transform=axes[1].transAxes)
    if waist is not None:
        axes[2].plot(series[:, 0], series[:, columns.index(f"jointTorques_{waist}_Nm")])
    axes[2].set_ylabel(f"{waist} motor torque [N·m]\n(+ = bending forward)")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
