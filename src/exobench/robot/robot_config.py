"""Which robot an experiment uses."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from exobench.io.config_file import StrictConfig
from exobench.robot.description import RobotDescription
from exobench.robot.inertial_error import InertialErrorConfig, with_inertial_errors
from exobench.robot.jvrc1 import jvrc1_description
from exobench.robot.model import RobotModel, load_robot_model
from exobench.robot.point_mass import PointMass


def wrist_loads(mass_kg: float) -> list[PointMass]:
    """Point masses of ``mass_kg`` at each wrist (none for zero)."""
    if mass_kg == 0.0:
        return []
    return [
        PointMass("load_right_wrist", "right_wrist", mass_kg),
        PointMass("load_left_wrist", "left_wrist", mass_kg),
    ]


class RobotConfig(StrictConfig):
    """The robot of an experiment.

    Attributes:
        urdf: A URDF to use instead of the bundled JVRC-1. Joint groups, frames and soles are
            JVRC-1's, so another robot needs a description file (``description``).
        description: A YAML robot description (see `RobotDescription`); overrides ``urdf``.
        knee_bend_rad: Knee flexion of the standing posture [rad]; the description's when null.
        model_error: How far the controller's model is off the robot's inertial parameters
            (the simulated world always uses the true ones).
    """

    urdf: Path | None = None
    description: Path | None = None
    knee_bend_rad: float | None = Field(default=None, ge=0.0, le=1.5)
    model_error: InertialErrorConfig = InertialErrorConfig()

    def load(self, fixed_base: bool, load_kg_per_wrist: float) -> RobotModel:
        """The robot model, with ``load_kg_per_wrist`` at each wrist as point masses."""
        return load_robot_model(
            self.resolve(), fixed_base=fixed_base, point_masses=wrist_loads(load_kg_per_wrist)
        )

    def load_believed(self, fixed_base: bool, load_kg_per_wrist: float) -> RobotModel:
        """The model the controller works with: `load`'s, off by ``model_error``.

        The errors are drawn on the robot's own bodies; the loads it is told of stay exact.
        """
        if not self.model_error.enabled:
            return self.load(fixed_base, load_kg_per_wrist)
        bare = load_robot_model(self.resolve(), fixed_base=fixed_base)
        believed = with_inertial_errors(bare, self.model_error)
        loads = wrist_loads(load_kg_per_wrist)
        return believed.with_point_masses(loads) if loads else believed

    def resolve(self) -> RobotDescription:
        """The robot description this config names."""
        from exobench.io.config_file import load_config

        if self.description is not None:
            return load_config(RobotDescription, self.description)
        base = jvrc1_description()
        if self.urdf is not None:
            return base.model_copy(update={"urdf": self.urdf})
        return base
