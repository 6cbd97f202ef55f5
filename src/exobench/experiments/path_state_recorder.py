"""`PathStateRecorder`: the path follower's state every control period (``controller.csv``)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import Controller, PathFollower
from exobench.errors import SimulationError
from exobench.experiments.recorder import Recorder
from exobench.motion.path_table import PathTable
from exobench.robot.interface import Sensors

CONTROLLER_COLUMNS = ("time_s", "x", "x_rate_per_s", "assist_estimate_Nm", "reference_Nm")
"""Columns of the rows `PathStateRecorder` keeps."""


class PathStateRecorder(Recorder):
    """Keeps ``(t, x, ẋ, τ̂_ast, f(x))`` after each step of a `PathFollower`.

    Args:
        reference: ``f(x)`` of the assisted joint [N·m].
    """

    def __init__(self, reference: PathTable) -> None:
        self.reference = reference
        self.rows: list[tuple[float, float, float, float, float]] = []
        self._follower: PathFollower | None = None

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Check that the controller follows a path; forget earlier rows."""
        if not isinstance(controller, PathFollower):
            raise SimulationError(f"{type(controller).__name__} does not follow a path")
        # Checked once here: a protocol check costs microseconds, too much for every step.
        self._follower = controller
        self.rows = []

    def after_step(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Keep the state the controller reached from this reading."""
        follower = self._follower
        if follower is None:
            raise SimulationError("PathStateRecorder.after_step called before start")
        x = follower.x
        self.rows.append(
            (
                sensors.time_s,
                x,
                follower.x_rate,
                follower.assist_estimate_Nm,
                float(self.reference.scalar(x)[0]),
            )
        )

    def table(self) -> NDArray[np.float64]:
        """The rows of `CONTROLLER_COLUMNS`, one per control period."""
        return np.array(self.rows)
