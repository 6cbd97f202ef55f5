"""`Recorder`: what the control loop calls around every control period (pluggable logging)."""

from __future__ import annotations

from exobench.control.controller import Controller
from exobench.robot.interface import Sensors


class Recorder:
    """Base class of the loop's recorders; every hook does nothing unless overridden.

    Per control period ``k`` the loop calls `after_step` with the reading the controller just
    acted on (the controller's state already updated), sends the command, reads the sensors
    again and calls `after_command` with the new reading. `finish` gets the last reading.
    """

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Called once after ``controller.reset(sensors)``."""

    def after_step(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Called after ``controller.step(sensors)`` of period ``k``."""

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Called after period ``k``'s command was carried out, with the reading at its end."""

    def finish(self, sensors: Sensors, controller: Controller) -> None:
        """Called once after the last period, with the last reading."""
