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
        n_joints: Number of joints it commands.
    """

    def __init__(self, n_joints: int) -> None:
        self.n_joints = n_joints
        self._target: FloatArray | None = None

    def reset(self, target_rad: FloatArray) -> None:
        """Set the posture to hold [rad], in joint order."""
        target = np.asarray(target_rad, dtype=float)
        if target.shape != (self.n_joints,):
            raise SimulationError(f"posture must have {self.n_joints} angles, got {target.shape}")
        self._target = target.copy()

    def step(self, sensors: Sensors) -> JointCommand:
        """The command for this control period (the held posture)."""
        if self._target is None:
            raise SimulationError("PostureHoldController.step called before reset")
        return JointCommand(positions_rad=self._target)
