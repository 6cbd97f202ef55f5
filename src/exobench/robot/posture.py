"""Named postures an experiment can hold: standing, or bent forward as at the start of a lift."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from exobench.errors import RobotModelError
from exobench.io.config_file import StrictConfig
from exobench.robot.description import RobotDescription
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import StandingPosture, solve_standing_posture


class PostureConfig(StrictConfig):
    """A balanced posture with both feet flat (see `solve_standing_posture`).

    ``bent`` bends the trunk forward at the waist with hips and knees flexed and the arms
    hanging vertically; ``lift_start`` is the built-in lift's start (and end), bent further;
    ``stand`` is the upright standing posture. Unset angles take the robot description's value
    for the named posture (its ``postures``).

    Attributes:
        name: ``stand``, ``bent`` or ``lift_start``.
        knee_rad: Knee flexion [rad].
        pelvis_pitch_rad: Forward pitch of the pelvis [rad].
        waist_pitch_rad: Waist pitch, trunk forward positive (``WAIST_P`` on JVRC-1) [rad].
    """

    name: Literal["stand", "bent", "lift_start"] = "bent"
    knee_rad: float | None = Field(default=None, ge=0, le=2.5)
    pelvis_pitch_rad: float | None = Field(default=None, ge=-0.3, le=1.2)
    waist_pitch_rad: float | None = Field(default=None, ge=-0.5, le=1.05)

    def values(self, description: RobotDescription) -> dict[str, float]:
        """The three angles, the description's for those unset [rad]."""
        preset = description.postures[self.name].model_dump()
        return {
            key: float(preset[key] if getattr(self, key) is None else getattr(self, key))
            for key in ("knee_rad", "pelvis_pitch_rad", "waist_pitch_rad")
        }

    def solve(self, robot: RobotModel) -> StandingPosture:
        """The balanced posture for ``robot`` (point masses included)."""
        description = robot.description
        v = self.values(description)
        trunk = v["pelvis_pitch_rad"] + v["waist_pitch_rad"]
        joints: dict[str, float] = {}
        if v["waist_pitch_rad"] != 0.0:
            if description.waist_pitch_joint is None:
                raise RobotModelError(
                    f"{description.name} names no waist pitch joint",
                    hint="set waist_pitch_joint in the robot description",
                )
            joints[description.waist_pitch_joint] = v["waist_pitch_rad"]
        # Arms hang vertically: the shoulders (or elbows) undo the trunk's forward pitch.
        standing = description.standing_joints_rad
        joints |= {name: standing.get(name, 0.0) - trunk for name in description.arm_pitch_joints}
        return solve_standing_posture(
            robot, v["knee_rad"], pelvis_pitch_rad=v["pelvis_pitch_rad"], joints_rad=joints
        )
