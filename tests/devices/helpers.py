"""Building a plant whose robot wears a device, and Pinocchio's view of its state."""

from __future__ import annotations

import numpy as np

from exobench.devices import build_device
from exobench.robot.interface import JointCommand
from exobench.robot.model import load_robot_model
from exobench.robot.posture import PostureConfig
from exobench.robot.robot_config import wrist_loads
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene


def plant_with_device(config, posture: str = "bent", load_kg: float = 2.0):
    """A plant holding a posture with a device on; returns plant, device and hold command."""
    robot = load_robot_model(point_masses=wrist_loads(load_kg))
    device = build_device(robot, config)
    posture_q = PostureConfig(name=posture).solve(robot)
    plant = MujocoPlant(build_scene(robot, devices=[device]), posture_q.q)
    return plant, device, JointCommand(posture_q.joint_positions)


def pinocchio_configuration(plant) -> np.ndarray:
    """Pinocchio configuration of the robot in the plant's current MuJoCo state."""
    scene, qpos = plant.scene, plant.data.qpos
    w, x, y, z = qpos[3:7]
    return scene.robot.configuration(qpos[scene.qpos_index], qpos[0:3], np.array([x, y, z, w]))
