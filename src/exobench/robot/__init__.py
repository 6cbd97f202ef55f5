"""What the controller knows about the robot: the model, its frames, groups and dynamics."""

from exobench.robot.description import RobotDescription, SoleDescription
from exobench.robot.jvrc1 import jvrc1_description
from exobench.robot.model import RobotModel, load_robot_model
from exobench.robot.point_mass import PointMass

__all__ = [
    "PointMass",
    "RobotDescription",
    "RobotModel",
    "SoleDescription",
    "jvrc1_description",
    "load_robot_model",
]
