"""An ideal torque source: a massless, pure couple between the trunk and the thighs.

It has no bodies: each step it applies ``−τ ŷ`` to the trunk link and ``+τ/2 ŷ`` to each thigh
link, ``ŷ`` the trunk's lateral axis in world axes and ``τ`` the extension torque of the profile.
Its generalized force on the robot is therefore exactly ``Σ J_ω,bᵀ n_b`` over those links, which
the tests recompute with Pinocchio.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.devices.config import IdealTorqueConfig
from exobench.devices.generalized_force import to_pinocchio_generalized
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice

if TYPE_CHECKING:
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]


class IdealTorqueDevice(SimulatedDevice):
    """The ideal torque couple.

    Args:
        robot: The robot.
        config: The torque profile.
    """

    name = "ideal-torque"

    def __init__(self, robot: RobotModel, config: IdealTorqueConfig) -> None:
        super().__init__(robot)
        self.config = config
        self.times = np.array([p.time_s for p in config.profile])
        self.torques = np.array([p.torque_Nm for p in config.profile])
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("torque profile times must increase strictly")
        self.torque_Nm = 0.0
        self.links = (
            robot.frame_name("trunk"),
            robot.frame_name("right_thigh"),
            robot.frame_name("left_thigh"),
        )

    @property
    def state_columns(self) -> list[str]:
        """The couple's extension torque."""
        return ["extension_torque_Nm"]

    def state_row(self) -> FloatArray:
        """Values of `state_columns`."""
        return np.array([self.torque_Nm])

    def torque_at(self, time_s: float) -> float:
        """Extension torque of the profile at ``time_s`` [N·m]."""
        return float(np.interp(time_s, self.times, self.torques))

    def bind(self, scene: Scene) -> None:
        """Resolve ids."""
        super().bind(scene)
        self.bodies = [scene.model.body(link).id for link in self.links]
        self._qfrc = np.zeros(scene.model.nv)

    def reset(self, data: mujoco.MjData) -> None:
        """Nothing to put on."""
        self.torque_Nm = 0.0

    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Apply the couple."""
        model = self.scene.model
        self.torque_Nm = self.torque_at(float(data.time))
        lateral = data.xmat[self.bodies[0]].reshape(3, 3)[:, 1]
        zero = np.zeros(3)
        self._qfrc[:] = 0.0
        for body, share in zip(self.bodies, (-1.0, 0.5, 0.5), strict=True):
            moment = share * self.torque_Nm * lateral
            mujoco.mj_applyFT(model, data, zero, moment, data.xpos[body], body, self._qfrc)
        data.qfrc_applied += self._qfrc
        self.robot_force = to_pinocchio_generalized(self.scene, self._qfrc, data.qpos)
        self.actuator_force = self.robot_force.copy()
