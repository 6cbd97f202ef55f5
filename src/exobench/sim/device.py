"""What `sim/` requires of a device the simulated robot wears (implemented in `exobench.devices`).

A device is configured, never known to the controllers. In the scene it may add bodies, joints
and sites; every physics step (between ``mj_step1`` and ``mj_step2``) it computes and applies its
forces, and keeps a ground-truth row: the generalized force it exerts on the robot, the part due
to its actuators alone, and its internal state.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.robot.model import RobotModel

if TYPE_CHECKING:
    from exobench.sim.physics_substeps import PeriodArguments
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]


def robot_force_columns(robot: RobotModel, prefix: str) -> list[str]:
    """Column names of a generalized force on the robot (Pinocchio order and convention)."""
    columns = []
    if not robot.fixed_base:
        columns += [f"{prefix}_base_f{a}_N" for a in "xyz"]
        columns += [f"{prefix}_base_m{a}_Nm" for a in "xyz"]
    columns += [f"{prefix}_{name}_Nm" for name in robot.joint_names]
    return columns


def device_truth_prefix(device: SimulatedDevice, devices: Sequence[SimulatedDevice]) -> str:
    """The prefix of ``device``'s columns in a plant's device log: none when it is alone."""
    return "" if len(devices) == 1 else f"{device.name}_"


class SimulatedDevice(ABC):
    """Base class of the devices the simulated robot can wear.

    Subclasses set `name`, `truth_columns` and implement the hooks. The generalized force and
    the actuator part are written to `robot_force` and `actuator_force` by `step`.
    """

    name: str = "device"
    #: Whether `run_period` integrates whole control periods in compiled code; the plant then
    #: hands it each period of a robot that wears this device alone.
    runs_compiled_periods: bool = False

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        self.robot_force = np.zeros(robot.nv)
        self.actuator_force = np.zeros(robot.nv)
        self._scene: Scene | None = None

    @property
    def scene(self) -> Scene:
        """The scene the device is bound to."""
        if self._scene is None:
            raise RuntimeError(f"{self.name} is not bound to a compiled scene")
        return self._scene

    @property
    def truth_columns(self) -> list[str]:
        """Names of the ground-truth columns (generalized forces first, then device state)."""
        return [
            *robot_force_columns(self.robot, "device_tau"),
            *robot_force_columns(self.robot, "device_actuator_tau"),
            *self.state_columns,
        ]

    @property
    def state_columns(self) -> list[str]:
        """Names of the device-specific truth columns."""
        return []

    def state_row(self) -> FloatArray:
        """The device-specific truth values, in `state_columns` order."""
        return np.zeros(0)

    @property
    def contact_columns(self) -> tuple[tuple[str, str, FloatArray], ...]:
        """Where the device touches the robot.

        Each contact's truth-column stem (its force is ``{stem}_f{x,y,z}_N`` in `state_columns`,
        world axes), the robot link and the point in that link [m]. Empty for a device that
        acts only through generalized forces.
        """
        return ()

    def truth_row(self) -> FloatArray:
        """Ground truth of the last step, in `truth_columns` order."""
        return np.concatenate([self.robot_force, self.actuator_force, self.state_row()])

    def add_to_spec(self, spec: mujoco.MjSpec) -> None:  # noqa: B027 - optional hook
        """Add the device's bodies, joints and sites to the scene (before compiling)."""

    def bind(self, scene: Scene) -> None:
        """Resolve names to ids in the compiled scene."""
        self._scene = scene

    @abstractmethod
    def reset(self, data: mujoco.MjData) -> None:
        """Put the device on the robot in its current configuration (kinematics computed)."""

    @abstractmethod
    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Compute and apply the device's forces for one physics step of ``dt_s`` [s].

        Called after ``mj_step1`` (positions and velocities evaluated) and before ``mj_step2``;
        adds to ``data.qfrc_applied`` and fills `robot_force` and `actuator_force`.
        """

    def run_period(self, period: PeriodArguments, rows: FloatArray) -> float:
        """Integrate one control period in compiled code (`runs_compiled_periods` devices).

        What `MujocoPlant`'s Python loop does step by step, the same doubles: the servos,
        ``mj_step1``, this device's `step`, ``mj_step2``, the truth rows.

        Args:
            period: The plant's arrays and clock.
            rows: This period's rows of the device log (``[time, *truth_row()]`` each), or
                none when no truth is logged.

        Returns:
            ``data.time`` at the end [s].
        """
        raise NotImplementedError(f"{self.name} runs its physics steps in Python only")
