"""The control loop of every simulated run: read sensors, step the controller, command."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from exobench.experiments.progress import progress_bar
from exobench.experiments.sensor_table import sensor_row
from exobench.robot.interface import JointCommand, Robot, Sensors


class Controller(Protocol):
    """Anything with ``step(sensors) -> command``."""

    def step(self, sensors: Sensors) -> JointCommand:
        """The command for this control period."""
        ...


def run_control_loop(
    robot: Robot,
    controller: Controller,
    steps: int,
    label: str,
    show_progress: bool = True,
    after_step: Callable[[int], None] | None = None,
) -> tuple[NDArray[np.float64], float]:
    """Run ``steps`` control periods and record every sensor reading.

    Args:
        robot: The robot (simulated or not).
        controller: The controller.
        steps: Number of control periods.
        label: Label of the progress bar.
        show_progress: Show the progress bar.
        after_step: Called with the step index after each command (e.g. to keep postures).

    Returns:
        The readings (``steps + 1`` rows of `sensor_columns`, the last one after the last
        command) and the wall time of the loop [s].
    """
    rows = []
    start = time.perf_counter()
    with progress_bar(label, steps, enabled=show_progress) as advance:
        for k in range(steps):
            sensors = robot.read()
            rows.append(sensor_row(sensors))
            robot.command(controller.step(sensors))
            if after_step is not None:
                after_step(k)
            advance()
    wall_s = time.perf_counter() - start
    rows.append(sensor_row(robot.read()))
    return np.vstack(rows), wall_s
