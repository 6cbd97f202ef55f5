"""Assistive devices for the simulated world; each is configured, never known to controllers."""

from __future__ import annotations

from exobench.devices.config import (
    DEVICE_TYPES,
    DeviceConfig,
    IdealTorqueConfig,
    PassiveElasticConfig,
    PneumaticLumbarConfig,
)
from exobench.devices.ideal_torque import IdealTorqueDevice
from exobench.devices.passive_elastic import PassiveElasticDevice
from exobench.devices.pneumatic_lumbar import PneumaticLumbarDevice
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice


def build_device(robot: RobotModel, config: DeviceConfig) -> SimulatedDevice:
    """The simulated device a config describes.

    Args:
        robot: The robot that wears it.
        config: The device config (its ``type`` selects the device).

    Returns:
        The device, ready to be added to a scene.
    """
    if isinstance(config, PneumaticLumbarConfig):
        return PneumaticLumbarDevice(robot, config)
    if isinstance(config, PassiveElasticConfig):
        return PassiveElasticDevice(robot, config)
    return IdealTorqueDevice(robot, config)


__all__ = [
    "DEVICE_TYPES",
    "DeviceConfig",
    "IdealTorqueConfig",
    "PassiveElasticConfig",
    "PneumaticLumbarConfig",
    "SimulatedDevice",
    "build_device",
]
