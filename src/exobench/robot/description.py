"""A robot description: the URDF plus what the URDF does not say (groups, named frames, soles)."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from exobench.io.config_file import StrictConfig


class SoleDescription(StrictConfig):
    """A foot sole: the flat contact rectangle under a foot link.

    When ``center_m`` and ``half_extents_m`` are omitted they are fitted to the bounding box of the
    link's collision mesh (the sole is the mesh's lowest face in the link frame).

    Attributes:
        link: The foot link that carries the sole.
        center_m: Centre of the sole's bottom face in the link frame [m].
        half_extents_m: Half length (x) and half width (y) of the sole [m].
    """

    link: str
    center_m: tuple[float, float, float] | None = None
    half_extents_m: tuple[float, float] | None = None


class LegPitchChain(StrictConfig):
    """The pitch joints of one leg, from hip to ankle, used to solve a standing posture.

    Attributes:
        hip: Hip pitch joint (flexion negative on JVRC-1).
        knee: Knee pitch joint (flexion positive).
        ankle: Ankle pitch joint.
    """

    hip: str
    knee: str
    ankle: str


class RobotDescription(StrictConfig):
    """Everything exobench needs to know about a robot besides its URDF.

    Attributes:
        name: Short name of the robot.
        urdf: Path to the URDF file.
        package_dirs: Map from a ROS package name to its folder, to resolve ``package://`` URIs.
        joint_groups: Named groups of joints (legs, waist, arms, neck, hands).
        frames: Named frames: role (``imu_accelerometer``, ``right_ft_sensor``, ...) to URDF link.
        soles: Right and left soles.
        legs: Pitch chains of the right and left leg.
        standing_joints_rad: Joint angles of the standing posture that are not solved [rad].
        standing_knee_rad: Knee flexion of the standing posture ("knees slightly bent") [rad].
        waist_pitch_joint: The joint that bends the trunk forward (the lumbar joint).
        shoulder_pitch_joints: The shoulder pitch joints (right, left), to keep arms hanging.
    """

    name: str
    urdf: Path
    package_dirs: dict[str, Path] = Field(default_factory=dict)
    joint_groups: dict[str, tuple[str, ...]] = Field(default_factory=dict)
    frames: dict[str, str] = Field(default_factory=dict)
    soles: dict[str, SoleDescription] = Field(default_factory=dict)
    legs: dict[str, LegPitchChain] = Field(default_factory=dict)
    standing_joints_rad: dict[str, float] = Field(default_factory=dict)
    standing_knee_rad: float = 0.5
    waist_pitch_joint: str | None = None
    shoulder_pitch_joints: tuple[str, ...] = ()


def generic_description(urdf: Path) -> RobotDescription:
    """A description of an arbitrary URDF: no groups, frames or soles, just the file.

    Args:
        urdf: The URDF file.

    Returns:
        A description named after the URDF's ``<robot name>``.
    """
    from exobench.robot.urdf import parse_urdf

    return RobotDescription(name=parse_urdf(urdf).get("name", urdf.stem), urdf=urdf)
