"""The `Robot` protocol between controllers and a robot, simulated or real.

A controller sees only what a real humanoid's sensors report: encoders, joint torques (as a
current sensor reports them), the 6-axis F/T sensors at the ankles and the base IMU. The
simulator's ground truth never travels through this interface.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Wrench:
    """A force and moment.

    Attributes:
        force_N: Force [N].
        moment_Nm: Moment [N·m].
    """

    force_N: FloatArray
    moment_Nm: FloatArray


@dataclass(frozen=True)
class Sensors:
    """One reading of all sensors.

    Joint vectors follow `RobotModel.joint_names`. Foot wrenches are what the ground exerts on
    the robot through each sole, in the F/T sensor frame, about its origin (so ``force_N[2] > 0``
    when standing on flat ground).

    Attributes:
        time_s: Time of the reading [s].
        joint_positions_rad: Encoders [rad].
        joint_velocities_rad_s: Joint velocities [rad/s].
        joint_torques_Nm: Joint torques as the current sensors report them [N·m].
        foot_wrenches: Ankle F/T readings by side (``"right"``, ``"left"``).
        gyro_rad_s: Base angular velocity in the IMU frame [rad/s].
        accelerometer_m_s2: Base specific force in the IMU frame (reads +g at rest) [m/s²].
    """

    time_s: float
    joint_positions_rad: FloatArray
    joint_velocities_rad_s: FloatArray
    joint_torques_Nm: FloatArray
    foot_wrenches: dict[str, Wrench]
    gyro_rad_s: FloatArray
    accelerometer_m_s2: FloatArray


@dataclass(frozen=True)
class FallVerdict:
    """Whether and when the robot fell.

    Attributes:
        fell: True if a fall (or a divergence) was detected.
        time_s: When it first was (None if it was not).
        reason: What was exceeded.
    """

    fell: bool
    time_s: float | None = None
    reason: str = ""


@dataclass(frozen=True)
class JointCommand:
    """Joint position targets for the servos.

    Attributes:
        positions_rad: Target angle of every joint, in `RobotModel.joint_names` order [rad].
    """

    positions_rad: FloatArray


class Robot(Protocol):
    """What a controller may do with a robot: read its sensors and command its servos.

    ``command`` sends targets that the servos hold for one control period; the next ``read``
    returns the sensors at the end of that period.
    """

    @property
    def control_period_s(self) -> float:
        """The control period [s]."""
        ...

    def read(self) -> Sensors:
        """The latest sensor reading."""
        ...

    def command(self, command: JointCommand) -> None:
        """Send joint targets for the next control period."""
        ...
