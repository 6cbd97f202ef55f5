"""Where the markers of a Plug-in-Gait-like set sit on the robot: link frames and nominal offsets.

The robot description's ``landmarks`` give them. They are the starting values of the morphing's
marker offsets (identified from the trial, see `identify_morphing`), so they need to be near,
not exact: the surface of the robot's link where the marker's human landmark would be. Offsets
are in the link's frame (x forward, y left, z up in the robot's zero posture) [m].
"""

from __future__ import annotations

from dataclasses import dataclass

from exobench.errors import RetargetError
from exobench.robot.model import RobotModel


@dataclass(frozen=True)
class RobotLandmark:
    """A marker's place on the robot.

    Attributes:
        link: The link frame it is attached to (a Pinocchio frame of the robot model).
        offset_m: Nominal position in that frame [m].
    """

    link: str
    offset_m: tuple[float, float, float]


def robot_landmarks(robot: RobotModel) -> dict[str, RobotLandmark]:
    """The robot's built-in landmarks: its description's ``landmarks``.

    Raises:
        RetargetError: If its description places none.
    """
    placed = robot.description.landmarks
    if not placed:
        raise RetargetError(
            f"{robot.description.name}'s description places no landmarks for the markers",
            hint="add landmarks (marker name: {link, offset_m}) to its robot description",
        )
    return {name: RobotLandmark(p.link, p.offset_m) for name, p in placed.items()}
