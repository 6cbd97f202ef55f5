"""The load and the device on the robot, from the person's: point masses for balance.

The load is scaled by the robot's mass over the person's, so that it is the same share of body
weight on both: that keeps the load's part of the lumbar moment and of the balance problem in
proportion (a 10 kg load is 13 % of a 75 kg person and becomes 8.3 kg on the 62.4 kg JVRC-1).
It is split over the wrists. The device the robot wears is the simulated one, so its own mass
is used, as a point mass on the back of the trunk, not the person's device.
"""

from __future__ import annotations

from pydantic import Field

from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel
from exobench.robot.point_mass import PointMass
from exobench.robot.robot_config import wrist_loads


class WornDeviceMass(StrictConfig):
    """The mass of the device the robot wears, for the retargeting's balance.

    Attributes:
        mass_kg: Its mass [kg] (the simulated pneumatic device's frame: 2.5 kg).
        frame: The robot frame that carries it.
        offset_m: Its centre in that frame [m].
    """

    mass_kg: float = Field(default=2.5, ge=0.0, le=50.0)
    frame: str = "trunk"
    offset_m: tuple[float, float, float] = (-0.15, 0.0, 0.2)


def robot_load_kg(load_kg: float, person_mass_kg: float | None, robot_mass_kg: float) -> float:
    """The robot's total load for a person's (same share of body weight) [kg].

    Without the person's mass the load is taken as it is.
    """
    if person_mass_kg is None:
        return load_kg
    return load_kg * robot_mass_kg / person_mass_kg


def with_load_and_device(
    robot: RobotModel, load_kg: float, device: WornDeviceMass | None
) -> RobotModel:
    """The robot carrying ``load_kg`` (split over the wrists) and the device as point masses."""
    masses = wrist_loads(load_kg / 2.0)
    if device is not None and device.mass_kg > 0:
        masses.append(PointMass("device_back", device.frame, device.mass_kg, device.offset_m))
    return robot.with_point_masses(masses) if masses else robot
