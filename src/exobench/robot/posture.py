"""Named postures an experiment can hold: standing, or bent forward as at the start of a lift."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from exobench.errors import RobotModelError
from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import StandingPosture, solve_standing_posture

PRESETS: dict[str, dict[str, float]] = {
    "stand": {"knee_rad": 0.5, "pelvis_pitch_rad": 0.0, "waist_pitch_rad": 0.0},
    "bent": {"knee_rad": 1.0, "pelvis_pitch_rad": 0.0, "waist_pitch_rad": 0.8},
}


class PostureConfig(StrictConfig):
    """A balanced posture with both feet flat (see `solve_standing_posture`).

    ``bent`` bends the trunk forward at the waist with hips and knees flexed and the arms
    hanging vertically, the start of a lift; ``stand`` is the upright standing posture.
    Unset angles take the preset's value.

    Attributes:
        name: ``stand`` or ``bent``.
        knee_rad: Knee flexion [rad].
        pelvis_pitch_rad: Forward pitch of the pelvis [rad].
        waist_pitch_rad: Waist pitch, trunk forward positive (``WAIST_P``) [rad].
    """

    name: Literal["stand", "bent"] = "bent"
    knee_rad: float | None = Field(default=None, ge=0, le=2.5)
    pelvis_pitch_rad: float | None = Field(default=None, ge=-0.3, le=1.2)
    waist_pitch_rad: float | None = Field(default=None, ge=-0.5, le=1.05)

    def values(self) -> dict[str, float]:
        """The three angles, preset values filled in [rad]."""
        preset = PRESETS[self.name]
        return {
            key: preset[key] if getattr(self, key) is None else float(getattr(self, key))
            for key in preset
        }

    def solve(self, robot: RobotModel) -> StandingPosture:
        """The balanced posture for ``robot`` (point masses included)."""
        v = self.values()
        description = robot.description
        trunk = v["pelvis_pitch_rad"] + v["waist_pitch_rad"]
        joints: dict[str, float] = {}
        if v["waist_pitch_rad"] != 0.0:
            if description.waist_pitch_joint is None:
                raise RobotModelError(
                    f"{description.name} names no waist pitch joint",
                    hint="set waist_pitch_joint in the robot description",
                )
            joints[description.waist_pitch_joint] = v["waist_pitch_rad"]
        # Arms hang vertically: the shoulders undo the trunk's forward pitch.
        joints |= {name: -trunk for name in description.shoulder_pitch_joints}
        return solve_standing_posture(
            robot, v["knee_rad"], pelvis_pitch_rad=v["pelvis_pitch_rad"], joints_rad=joints
        )
