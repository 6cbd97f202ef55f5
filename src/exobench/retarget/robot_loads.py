"""The load and the device on the robot, from the person's: point masses for balance.

The load is scaled by the robot's mass over the person's, so that it is the same share of body
weight on both: that keeps the load's part of the lumbar moment and of the balance problem in
proportion (a 10 kg load is 13 % of a 75 kg person and becomes 8.3 kg on the 62.4 kg JVRC-1).
It is split over the wrists. The device the robot wears is the simulated one, so its own masses
are used, not the person's device: its back frame as a point mass on the trunk and each thigh
arm on its thigh (the defaults are the simulated pneumatic device's, `LumbarFrameConfig`; a test
keeps them equal).
"""

from __future__ import annotations

from pydantic import Field

from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel
from exobench.robot.point_mass import PointMass
from exobench.robot.robot_config import wrist_loads


class WornDeviceMass(StrictConfig):
    """The masses of the device the robot wears, for the retargeting's balance.

    Attributes:
        mass_kg: Its total mass [kg] (the simulated lumbar device: 5 kg).
        arm_mass_fraction: Share of it in each thigh arm [-].
        frame: The robot frame that carries the back frame.
        offset_m: The back frame's centre of mass in that frame [m].
        arm_offset_m: Each thigh arm's centre of mass in its thigh's frame [m].
    """

    mass_kg: float = Field(default=5.0, ge=0.0, le=50.0)
    arm_mass_fraction: float = Field(default=0.12, ge=0.0, lt=0.5)
    frame: str = "trunk"
    offset_m: tuple[float, float, float] = (-0.14, 0.0, 0.06)
    arm_offset_m: tuple[float, float, float] = (0.0, 0.0, -0.1)

    def point_masses(self) -> list[PointMass]:
        """The back frame and the two thigh arms as point masses."""
        if self.mass_kg <= 0:
            return []
        arm = self.mass_kg * self.arm_mass_fraction
        masses = [PointMass("device_back", self.frame, self.mass_kg - 2 * arm, self.offset_m)]
        if arm > 0:
            masses += [
                PointMass(f"device_{side}_arm", f"{side}_thigh", arm, self.arm_offset_m)
                for side in ("right", "left")
            ]
        return masses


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
    if device is not None:
        masses += device.point_masses()
    return robot.with_point_masses(masses) if masses else robot
