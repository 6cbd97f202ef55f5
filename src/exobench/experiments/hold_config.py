"""The config of a hold run: a posture held while wearing a device switched on and off."""

from __future__ import annotations

from pydantic import Field

from exobench.devices import DeviceConfig, PneumaticLumbarConfig
from exobench.io.config_file import StrictConfig
from exobench.robot.posture import PostureConfig
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig


class HoldConfig(StrictConfig):
    """A posture held while wearing a device.

    Attributes:
        duration_s: Simulated time [s].
        posture: The posture held.
        load_kg_per_wrist: Mass held at each wrist [kg].
        device: The device worn (null: none).
        robot: The robot.
        sim: The simulated world.
        snapshot: Render a PNG of the robot wearing the device.
    """

    duration_s: float = Field(default=14.0, gt=0, le=3600)
    posture: PostureConfig = PostureConfig()
    load_kg_per_wrist: float = Field(default=2.0, ge=0, le=50)
    device: DeviceConfig | None = Field(default_factory=PneumaticLumbarConfig)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    snapshot: bool = True
