"""The morphing's segments: which joint placements of the robot one scale factor stretches.

A segment's scale multiplies the translations of its joints' placements (the vector from the
parent joint to the joint), so a scale of 1.08 on ``thigh`` makes both thighs 8 % longer; the
joints' axes and the links' orientations are unchanged. Left and right share a segment, as the
human model's tables do.
"""

from __future__ import annotations

from dataclasses import dataclass

from exobench.errors import RetargetError
from exobench.robot.model import RobotModel


@dataclass(frozen=True)
class MorphSegment:
    """One scaled segment.

    Attributes:
        name: The segment (``thigh``, ``trunk``, ...).
        joints: The joints whose placements it scales.
    """

    name: str
    joints: tuple[str, ...]


def robot_segments(robot: RobotModel) -> tuple[MorphSegment, ...]:
    """The robot's morphing segments: its description's ``morph_segments``.

    Raises:
        RetargetError: If its description defines none.
    """
    segments = robot.description.morph_segments
    if not segments:
        raise RetargetError(
            f"{robot.description.name}'s description defines no morphing segments",
            hint="add morph_segments (name: [joints]) to its robot description",
        )
    return tuple(MorphSegment(name, joints) for name, joints in segments.items())
