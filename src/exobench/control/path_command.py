"""Joint commands from a path: ``θ(x)`` on the path's joints, a fixed posture on the others."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.motion.path import JointPath
from exobench.robot.interface import JointCommand

FloatArray = NDArray[np.float64]


class PathCommand:
    """Builds the full joint command for a path parameter.

    Args:
        path: ``θ(x)``.
        joint_names: All joints of the robot, in command order.
        rest_rad: Angles of the joints the path does not move [rad], in command order.
    """

    def __init__(self, path: JointPath, joint_names: tuple[str, ...], rest_rad: FloatArray) -> None:
        self.path = path
        self.index = np.array([joint_names.index(n) for n in path.joint_names])
        self.rest = np.asarray(rest_rad, dtype=float).copy()
        self._all = path.joint_names == tuple(joint_names)

    def at(self, x: float) -> JointCommand:
        """The command that puts the robot at ``θ(x)``."""
        if self._all:
            return JointCommand(positions_rad=self.path.position_at(x))
        positions = self.rest.copy()
        positions[self.index] = self.path.position_at(x)
        return JointCommand(positions_rad=positions)
