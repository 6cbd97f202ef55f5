"""Which robot an experiment uses."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from exobench.io.config_file import StrictConfig
from exobench.robot.description import RobotDescription
from exobench.robot.jvrc1 import jvrc1_description


class RobotConfig(StrictConfig):
    """The robot of an experiment.

    Attributes:
        urdf: A URDF to use instead of the bundled JVRC-1. Joint groups, frames and soles are
            JVRC-1's, so another robot needs a description file (``description``).
        description: A YAML robot description (see `RobotDescription`); overrides ``urdf``.
        knee_bend_rad: Knee flexion of the standing posture [rad]; the description's when null.
    """

    urdf: Path | None = None
    description: Path | None = None
    knee_bend_rad: float | None = Field(default=None, ge=0.0, le=1.5)

    def resolve(self) -> RobotDescription:
        """The robot description this config names."""
        from exobench.io.config_file import load_config

        if self.description is not None:
            return load_config(RobotDescription, self.description)
        base = jvrc1_description()
        if self.urdf is not None:
            return base.model_copy(update={"urdf": self.urdf})
        return base
