"""`SensorRecorder`: every sensor reading of a run, one row per control period."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import Controller
from exobench.experiments.recorder import Recorder
from exobench.experiments.sensor_table import sensor_row
from exobench.robot.interface import Sensors


class SensorRecorder(Recorder):
    """Keeps the reading of every control period and the last one (`sensor_columns` rows)."""

    def __init__(self) -> None:
        self.rows: list[NDArray[np.float64]] = []

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Forget earlier rows."""
        self.rows = []

    def after_step(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Keep the reading the controller acted on."""
        self.rows.append(sensor_row(sensors))

    def finish(self, sensors: Sensors, controller: Controller) -> None:
        """Keep the reading after the last command."""
        self.rows.append(sensor_row(sensors))

    def table(self) -> NDArray[np.float64]:
        """The readings, ``steps + 1`` rows."""
        return np.vstack(self.rows)
