"""A passive back-support device: springs at the hinges that engage beyond a flexion angle."""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.devices.config import PassiveElasticConfig
from exobench.devices.lumbar_frame import SIDES, LumbarFrameMechanism
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice

if TYPE_CHECKING:
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]


def spring_extension_torque(
    angle_rad: float, stiffness_Nm_per_rad: float, engage_rad: float, max_Nm: float
) -> float:
    """Extension torque of an engaging spring, ``min(k (φ − φ₀), τ_max)`` past ``φ₀`` [N·m]."""
    return float(min(max(stiffness_Nm_per_rad * (angle_rad - engage_rad), 0.0), max_Nm))


class PassiveElasticDevice(SimulatedDevice):
    """The passive lumbar device in the MuJoCo scene (same mechanism, springs for muscles).

    Args:
        robot: The robot that wears it.
        config: Its configuration.
    """

    name = "passive-elastic"

    def __init__(self, robot: RobotModel, config: PassiveElasticConfig) -> None:
        super().__init__(robot)
        self.config = config
        self.mechanism = LumbarFrameMechanism(robot, config.frame)
        self.angles = np.zeros(2)
        self.hinge_torques = np.zeros(2)

    @property
    def state_columns(self) -> list[str]:
        """Per side hinge angle and spring torque, then the strap forces."""
        columns = []
        for side in SIDES:
            columns += [f"hinge_{side}_angle_rad", f"hinge_{side}_extension_torque_Nm"]
        return [*columns, *self.mechanism.attachment_columns]

    def state_row(self) -> FloatArray:
        """Values of `state_columns`."""
        row = []
        for i in range(2):
            row += [self.angles[i], -self.hinge_torques[i]]
        return np.concatenate([row, self.mechanism.attachment_forces.ravel()])

    def add_to_spec(self, spec: mujoco.MjSpec) -> None:
        """Add the mechanism."""
        self.mechanism.add_to_spec(spec)

    def bind(self, scene: Scene) -> None:
        """Resolve ids."""
        super().bind(scene)
        self.mechanism.bind(scene)

    def reset(self, data: mujoco.MjData) -> None:
        """Put the device on."""
        self.mechanism.reset(data)

    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Spring torques and strap forces for one step."""
        c = self.config
        self.angles = self.mechanism.hinge_angles(data)
        for i, angle in enumerate(self.angles):
            self.hinge_torques[i] = -spring_extension_torque(
                float(angle), c.stiffness_Nm_per_rad, c.engage_angle_rad, c.max_torque_Nm
            )
        self.mechanism.apply_forces(data, self.hinge_torques)
        self.robot_force, self.actuator_force = self.mechanism.robot_generalized_forces()
