"""`ContactMonitor`: the contact estimator run alongside the controller, every period."""

from __future__ import annotations

import numpy as np

from exobench.control.controller import Controller
from exobench.estimation.contact.contact_estimator import ContactEstimate, ContactEstimator
from exobench.experiments.recorder import Recorder
from exobench.robot.interface import Sensors


class ContactMonitor(Recorder):
    """Feeds every reading to a `ContactEstimator`; keeps the readings, estimates, residuals.

    Args:
        estimator: The estimator (reset at the loop's start).
    """

    def __init__(self, estimator: ContactEstimator) -> None:
        self.estimator = estimator
        self.estimates: list[ContactEstimate] = []
        self.residuals: list[np.ndarray] = []
        self.readings: list[Sensors] = []
        self.postures: list[np.ndarray] = []
        """The simulator's ``qpos`` per reading, where the run keeps them (for rendering)."""

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Start from the first reading."""
        self.estimates = [self.estimator.reset(sensors)]
        self.residuals = [self.estimator.observer.residual.copy()]
        self.readings = [sensors]

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Take the reading at the end of period ``k``."""
        self.estimates.append(self.estimator.step(sensors))
        self.residuals.append(self.estimator.observer.residual.copy())
        self.readings.append(sensors)
