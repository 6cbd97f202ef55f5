"""`exobench sim stand`: the robot holds its standing posture, with optional loads at the wrists."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from exobench.experiments.run_outputs import record_snapshot, write_scenario_run
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig
from exobench.sim.fall_detection import detect_fall
from exobench.sim.ground_truth import TRUTH_COLUMNS
from exobench.sim.snapshot import render_snapshot, scene_xml

GRAVITY_M_S2 = 9.81


class StandConfig(StrictConfig):
    """A standing run.

    Attributes:
        duration_s: Simulated time [s].
        load_kg_per_wrist: Mass held at each wrist [kg].
        robot: The robot.
        sim: The simulated world.
        snapshot: Render a PNG of the final posture.
    """

    duration_s: float = Field(default=10.0, gt=0, le=3600)
    load_kg_per_wrist: float = Field(default=0.0, ge=0, le=50)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    snapshot: bool = True


def stand_scenario(config: StandConfig) -> Scenario[FixedPlan]:
    """The scenario of a standing run: the loaded robot holds its standing posture."""
    return Scenario.assemble(
        config.robot,
        config.sim,
        config.load_kg_per_wrist,
        None,
        config.duration_s,
        lambda robot: hold_posture(solve_standing_posture(robot, config.robot.knee_bend_rad)),
    )


def run_stand(
    config: StandConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the standing experiment and write its run directory.

    Args:
        config: The experiment.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show a progress bar on stderr.

    Returns:
        The summary (also written as ``summary.json``).
    """
    scenario = stand_scenario(config)
    robot = scenario.robot
    with run_directory(out, overwrite) as partial:
        run = run_scenario(scenario, label="sim stand", show_progress=show_progress)
        summary = stand_summary(robot, run.series, run.truth, run.timing.wall_s, config)
        summary["mujoco_warnings"] = run.plant.warning_count()
        write_scenario_run(partial, config, robot, run)
        plot_stand(partial / "stand.png", robot, run.series, run.truth)
        if config.snapshot:
            shot = render_snapshot(
                scene_xml(run.plant.scene.spec), run.plant.data.qpos, partial / "snapshot.png"
            )
            record_snapshot(summary, shot)
        write_json(partial / "summary.json", summary)
    return summary


def stand_summary(
    robot: RobotModel,
    series: np.ndarray,
    truth: np.ndarray,
    wall_s: float,
    config: StandConfig,
) -> dict[str, Any]:
    """The figures of a standing run."""
    col = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
    com = truth[:, [col["com_x_m"], col["com_y_m"]]]
    drift = np.linalg.norm(com - com[0], axis=1)
    columns = sensor_columns(robot)
    fz = [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]
    last_second = series[:, 0] >= series[-1, 0] - 1.0
    foot_load = float(series[last_second][:, fz].sum(axis=1).mean())
    weight = robot.total_mass_kg * GRAVITY_M_S2
    torques = series[:, [columns.index(f"jointTorques_{n}_Nm") for n in robot.joint_names]]
    fall = detect_fall(truth)
    return {
        "robot": robot.description.name,
        "duration_s": config.duration_s,
        "load_kg_per_wrist": config.load_kg_per_wrist,
        "total_mass_kg": robot.total_mass_kg,
        "fell": fall.fell,
        "fall_time_s": fall.time_s,
        "fall_reason": fall.reason,
        "com_drift_m": float(drift.max()),
        "foot_force_sum_last_1s_N": foot_load,
        "weight_N": weight,
        "foot_force_weight_error_pct": 100.0 * (foot_load - weight) / weight,
        "max_abs_joint_torque_Nm": float(np.abs(torques).max()),
        "wall_time_s": wall_s,
        "realtime_factor": config.duration_s / wall_s,
    }


def plot_stand(path: Path, robot: RobotModel, series: np.ndarray, truth: np.ndarray) -> None:
    """Plot centre-of-mass drift and foot loads over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
    columns = sensor_columns(robot)
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    com = truth[:, [col["com_x_m"], col["com_y_m"]]]
    axes[0].plot(truth[:, 0], 1000 * (com[:, 0] - com[0, 0]), label="x (forward)")
    axes[0].plot(truth[:, 0], 1000 * (com[:, 1] - com[0, 1]), label="y (left)")
    axes[0].set_ylabel("CoM drift [mm]")
    axes[0].legend(loc="upper right")
    axes[0].set_title(f"{robot.description.name} standing, {robot.total_mass_kg:.1f} kg")
    for side in robot.soles:
        axes[1].plot(
            series[:, 0], series[:, columns.index(f"{side}FootWrench_fz_N")], label=f"{side} F/T"
        )
    total = series[:, [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]].sum(axis=1)
    axes[1].plot(series[:, 0], total, label="sum")
    axes[1].axhline(robot.total_mass_kg * GRAVITY_M_S2, color="k", ls="--", lw=0.8, label="weight")
    axes[1].set_ylabel("vertical force [N]")
    axes[1].set_xlabel("time [s]")
    axes[1].legend(loc="center right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
