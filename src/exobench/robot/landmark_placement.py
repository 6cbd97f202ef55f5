"""A marker's place on a robot: the link it sits on and where in that link's frame."""

from __future__ import annotations

from exobench.io.config_file import StrictConfig


class LandmarkPlacement(StrictConfig):
    """A marker placed on a robot link.

    Attributes:
        link: The robot link frame (a Pinocchio frame of the robot model).
        offset_m: Starting position in that frame (x forward, y left, z up in the zero
            posture) [m]; the morphing's identification moves it.
    """

    link: str
    offset_m: tuple[float, float, float]
