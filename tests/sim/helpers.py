"""Small helpers to run the plant in tests."""

from __future__ import annotations

from exobench.robot.interface import JointCommand
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene


def standing_plant(robot, config: SimConfig | None = None) -> tuple[MujocoPlant, JointCommand]:
    """A plant standing in the solved posture and the command that holds it."""
    posture = solve_standing_posture(robot)
    plant = MujocoPlant(build_scene(robot, config), posture.q)
    return plant, JointCommand(posture.joint_positions)


def hold(plant: MujocoPlant, command: JointCommand, seconds: float) -> None:
    """Hold a command for some simulated time."""
    for _ in range(round(seconds / plant.control_period_s)):
        plant.command(command)
