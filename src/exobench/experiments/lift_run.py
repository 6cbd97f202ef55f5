"""`exobench run CONFIG`: the robot reproduces the lift with a device, under a chosen tracker.

The controller sees only the robot's sensors; the device and its switch schedule belong to the
world. The run records what the sensors reported, the controller's state (``x``, ``τ̂_ast``,
``f(x)``), the device's ground truth, and summarizes how well the motion was reproduced.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_plots import plot_interaction_plane, plot_run
from exobench.experiments.lift_setup import LiftSetup
from exobench.experiments.lift_summary import LiftSummary, summarize_lift
from exobench.experiments.path_run import PathRunRecording, run_path_scenario
from exobench.experiments.path_state_recorder import CONTROLLER_COLUMNS
from exobench.experiments.posture_strip import render_strip, strip_postures
from exobench.experiments.run_figures import SnapshotFigures
from exobench.experiments.run_outputs import write_scenario_run
from exobench.experiments.scenario import Scenario
from exobench.io.run_directory import run_directory, write_json
from exobench.io.timeseries import write_timeseries_csv


def lift_scenario(config: LiftRunConfig) -> Scenario[LiftSetup]:
    """The scenario of a lift run: loaded robot, device, and the tracker over the lift."""
    return Scenario.from_config(config, lambda robot: LiftSetup(robot, config))


def simulate_lift(
    scenario: Scenario[LiftSetup], show_progress: bool = True, label: str = "run"
) -> PathRunRecording:
    """Run a lift scenario; record sensors, the tracker's state and postures."""
    return run_path_scenario(
        scenario, scenario.plan.reference, label=label, show_progress=show_progress
    )


def run_lift(
    config: LiftRunConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> LiftSummary:
    """Run the scenario and write its run directory.

    Args:
        config: The scenario.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show a progress bar on stderr.

    Returns:
        The summary (also written as ``summary.json``).
    """
    scenario = lift_scenario(config)
    robot, setup = scenario.robot, scenario.plan
    with run_directory(out, overwrite) as partial:
        record = simulate_lift(scenario, show_progress)
        run, controller_log = record.run, record.controller_log
        summary = summarize_lift(robot, setup, config, record)
        write_scenario_run(partial, config, robot, run)
        write_timeseries_csv(partial / "controller.csv", CONTROLLER_COLUMNS, controller_log)
        setup.trajectory.save(partial / "motion.csv")
        plot_run(partial / "run.png", robot, setup, run, controller_log)
        plot_interaction_plane(partial / "xtau.png", setup, controller_log)
        if config.render:
            chosen = strip_postures(record.postures, setup.lift_end_x, setup.path)
            shot = render_strip(run.plant, chosen, partial / "strip.png")
            summary = replace(
                summary,
                snapshot=SnapshotFigures.of(shot),
                strip_times_s=tuple(round(p.time_s, 2) for p in chosen),
            )
        write_json(partial / "summary.json", summary.as_json())
    return summary
