"""`FallMonitor`: the sensor-based fall detector run alongside the controller, every period."""

from __future__ import annotations

from exobench.control.controller import Controller
from exobench.estimation.fall_detector import FallDetectorConfig, G, SensorFallDetector
from exobench.experiments.recorder import Recorder
from exobench.robot.interface import FallVerdict, Sensors
from exobench.robot.model import RobotModel


class FallMonitor(Recorder):
    """Feeds every reading to a `SensorFallDetector` for the robot (loads included).

    Args:
        robot: The robot model (its mass and effort limits).
        config: The detector's thresholds.
    """

    def __init__(self, robot: RobotModel, config: FallDetectorConfig | None = None) -> None:
        # A robot on a stand stands on nothing: its soles' loads say nothing of a fall.
        weight = 0.0 if robot.fixed_base else robot.total_mass_kg * G
        self.detector = SensorFallDetector(
            weight, robot.joint_effort_limits(), robot.joint_names, config
        )

    @property
    def verdict(self) -> FallVerdict:
        """The detector's verdict so far."""
        return self.detector.verdict

    def start(self, sensors: Sensors, controller: Controller) -> None:
        """Start from the first reading."""
        self.detector.reset(sensors)

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        """Take the reading at the end of period ``k``."""
        self.detector.step(sensors)
