"""`exobench sim hold`: the robot holds a posture wearing a device that is switched on and off.

The robot's servos hold the posture; the device's valve follows the scenario's schedule. Settled
on and off, the change of each servo torque is minus the change of the device's generalized force
on that joint (statics: ``τ_servo + τ_dev = g(q)`` at the waist and hips, whose rows carry no
contact force), which is what `summarize_hold` reports and the tests check.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.hold_summary import HoldSummary, summarize_hold
from exobench.experiments.posture_recorder import PostureRecorder
from exobench.experiments.run_figures import SnapshotFigures
from exobench.experiments.run_outputs import write_scenario_run
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.experiments.settle_windows import device_schedule, settle_windows
from exobench.io.run_directory import run_directory, write_json
from exobench.robot.model import RobotModel
from exobench.sim.snapshot import render_snapshot, scene_xml, view_scale


def hold_scenario(config: HoldConfig) -> Scenario[FixedPlan]:
    """The scenario of a hold run: the loaded robot wearing the device holds a posture."""
    return Scenario.from_config(config, lambda robot: hold_posture(config.posture.solve(robot)))


def run_hold(
    config: HoldConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> HoldSummary:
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
        summary = summarize_hold(robot, config, run)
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
                scale=view_scale(robot),
            )
            summary = replace(summary, snapshot=SnapshotFigures.of(shot))
        write_json(partial / "summary.json", summary.as_json())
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
