"""What every simulated run writes: the resolved config, the sensor and truth tables."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import BaseModel

from exobench.experiments.scenario import ScenarioRun
from exobench.experiments.sensor_table import sensor_columns
from exobench.io.run_directory import write_resolved_config
from exobench.io.timeseries import write_timeseries_csv
from exobench.robot.model import RobotModel
from exobench.sim.ground_truth import TRUTH_COLUMNS


def write_run_tables(
    folder: Path, config: BaseModel, robot: RobotModel, series: np.ndarray, truth: np.ndarray
) -> None:
    """Write ``config.yaml``, ``timeseries.csv`` (sensors) and ``truth.csv`` (world truth)."""
    write_resolved_config(folder / "config.yaml", config)
    write_timeseries_csv(folder / "timeseries.csv", sensor_columns(robot), series)
    write_timeseries_csv(folder / "truth.csv", TRUTH_COLUMNS, truth)


def write_scenario_run(
    folder: Path, config: BaseModel, robot: RobotModel, run: ScenarioRun
) -> None:
    """`write_run_tables`, and ``device_truth.csv`` when the robot wore a device."""
    write_run_tables(folder, config, robot, run.series, run.truth)
    if run.plant.scene.devices:
        write_timeseries_csv(folder / "device_truth.csv", run.device_columns, run.device_truth)
