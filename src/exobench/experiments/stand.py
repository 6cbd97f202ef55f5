"""`exobench sim stand`: the robot holds its standing posture, with optional loads at the wrists."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from pydantic import Field

from exobench.experiments.run_figures import SnapshotFigures
from exobench.experiments.run_outputs import write_scenario_run
from exobench.experiments.scenario import FixedPlan, Scenario, hold_posture, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.experiments.stand_summary import GRAVITY_M_S2, StandSummary, summarize_stand
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig
from exobench.sim.ground_truth import TRUTH_COLUMNS
from exobench.sim.snapshot import render_snapshot, scene_xml, view_scale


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
) -> StandSummary:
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
        summary = summarize_stand(robot, run, config.duration_s, config.load_kg_per_wrist)
        write_scenario_run(partial, config, robot, run)
        plot_stand(partial / "stand.png", robot, run.series, run.truth)
        if config.snapshot:
            shot = render_snapshot(
                scene_xml(run.plant.scene.spec),
                run.plant.data.qpos,
                partial / "snapshot.png",
                scale=view_scale(robot),
            )
            summary = replace(summary, snapshot=SnapshotFigures.of(shot))
        write_json(partial / "summary.json", summary.as_json())
    return summary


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
