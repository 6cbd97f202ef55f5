"""`PostureHoldController`: keep every joint at a fixed target (the servos do the rest)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.errors import SimulationError
from exobench.robot.interface import JointCommand, Sensors

FloatArray = NDArray[np.float64]


class PostureHoldController:
    """Commands a constant posture, as a position-controlled humanoid holds a stance.

    Args:
        target_rad: The posture to hold [rad], in joint order.
    """

    def __init__(self, target_rad: FloatArray) -> None:
        self.target = np.asarray(target_rad, dtype=float).copy()
        self._command = JointCommand(positions_rad=self.target)
        self._started = False

    def reset(self, sensors: Sensors) -> None:
        """Check that the posture fits the robot that reports ``sensors``.

        Raises:
            SimulationError: If the posture has another number of angles than the robot joints.
        """
        n = sensors.joint_positions_rad.shape
        if self.target.shape != n:
            raise SimulationError(f"posture must have {n[0]} angles, got {self.target.shape}")
        self._started = True

    def step(self, sensors: Sensors) -> JointCommand:
        """The command for this control period (the held posture)."""
        if not self._started:
            raise SimulationError("PostureHoldController.step called before reset")
        return self._command
