"""`run_open_loop`: a run whose commands are known once the controller is reset, played at once.

A playback's command depends on the reading's time alone (`OpenLoopController`), and the times
of the readings are MuJoCo's clock, known in advance. The whole run's commands are then planned
after the first reading and the plant plays them in compiled code (`MujocoPlant.play`), which
costs a fraction of returning to Python every period; the readings and the truth are those
`run_control_loop` gives, bit for bit (the tests compare the two).
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import OpenLoopController
from exobench.experiments.control_loop import LoopTiming
from exobench.experiments.progress import progress_bar
from exobench.experiments.sensor_table import sensor_row
from exobench.sim.plant import MujocoPlant

FloatArray = NDArray[np.float64]


def run_open_loop(
    plant: MujocoPlant,
    controller: OpenLoopController,
    steps: int,
    label: str = "run",
    show_progress: bool = True,
) -> tuple[FloatArray, LoopTiming]:
    """Reset the controller on the first reading, then play ``steps`` periods of its commands.

    Args:
        plant: The simulated robot; it must play (`MujocoPlant.plays_compiled`).
        controller: The playback.
        steps: Number of control periods.
        label: Label of the progress bar.
        show_progress: Show the progress bar.

    Returns:
        The sensor table (``steps + 1`` rows of `sensor_columns`) and the timing; each step's
        duration is the planning's, shared evenly over the periods.
    """
    sensors = plant.read()
    controller.reset(sensors)
    start = time.perf_counter()
    commands = controller.commands_at(plant.period_times(steps))
    planning_us = (time.perf_counter() - start) * 1e6
    with progress_bar(label, steps, enabled=show_progress) as advance:

        def advanced(periods: int) -> None:
            for _ in range(periods):
                advance()

        readings = plant.play(commands, advanced)
    table = np.vstack([sensor_row(sensors), readings])
    wall_s = time.perf_counter() - start
    return table, LoopTiming(wall_s, (planning_us / max(steps, 1),) * steps)
