"""`PostureRecorder`: the simulated robot's configuration at chosen control periods."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import Controller, PathFollower
from exobench.experiments.recorder import Recorder
from exobench.robot.interface import Sensors
from exobench.sim.plant import MujocoPlant


@dataclass(frozen=True)
class RecordedPosture:
    """One kept configuration.

    Attributes:
        time_s: Time of the reading [s].
        x: The path parameter then (0 for a controller that follows no path) [-].
        qpos: MuJoCo ``qpos`` (for rendering).
    """

    time_s: float
    x: float
    qpos: NDArray[np.float64]


def every(period: int) -> Callable[[int], bool]:
    """Keep every ``period``-th control period, starting with the first."""
    return lambda k: k % period == 0


class PostureRecorder(Recorder):
    """Keeps ``qpos`` at the end of the control periods that ``keep`` selects.

    Args:
        plant: The simulated robot.
        keep: Which control periods to keep (by index).
    """

    def __init__(self, plant: MujocoPlant, keep: Callable[[int], bool]) -> None:
        self.plant = plant
        self.keep = keep
        self.postures: list[RecordedPosture] = []

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Forget earlier postures."""
        self.postures = []

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Keep the configuration reached, if period ``k`` is selected."""
        if self.keep(k):
            x = controller.x if isinstance(controller, PathFollower) else 0.0
            self.postures.append(RecordedPosture(sensors.time_s, x, self.plant.data.qpos.copy()))
