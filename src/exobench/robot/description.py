"""A robot description: the URDF plus what the URDF does not say (groups, named frames, soles)."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, model_validator

from exobench.io.config_file import StrictConfig
from exobench.robot.landmark_placement import LandmarkPlacement
from exobench.robot.lumbar_device_fit import LumbarDeviceFit
from exobench.robot.servo_gains import ServoGains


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


class PostureAngles(StrictConfig):
    """The three angles that shape a balanced posture with both feet flat.

    Attributes:
        knee_rad: Knee flexion [rad].
        pelvis_pitch_rad: Forward pitch of the pelvis [rad].
        waist_pitch_rad: Waist pitch, trunk forward positive [rad].
    """

    knee_rad: float = Field(ge=0, le=2.5)
    pelvis_pitch_rad: float = Field(default=0.0, ge=-0.3, le=1.2)
    waist_pitch_rad: float = Field(default=0.0, ge=-0.5, le=1.05)


def _jvrc1_postures() -> dict[str, PostureAngles]:
    return {
        "stand": PostureAngles(knee_rad=0.5),
        "bent": PostureAngles(knee_rad=1.0, waist_pitch_rad=0.8),
        "lift_start": PostureAngles(knee_rad=1.0, waist_pitch_rad=0.9),
    }


POSTURE_NAMES = ("stand", "bent", "lift_start")
"""The postures a description gives: upright, bent forward (holds), the built-in lift's start."""


class RobotDescription(StrictConfig):
    """Everything exobench needs to know about a robot besides its URDF.

    Attributes:
        name: Short name of the robot.
        urdf: Path to the URDF file (relative: to the description's folder, or to ``provider``'s).
        provider: The installed Python distribution that holds the URDF and its meshes
            (``example-robot-data``); ``urdf`` and ``package_dirs`` are then relative to the
            folder it is installed in. ``None``: they are relative to the description's folder.
        package_dirs: Map from a ROS package name to its folder, to resolve ``package://`` URIs.
        joint_groups: Named groups of joints (legs, waist, arms, neck, hands).
        frames: Named frames: role (``imu_accelerometer``, ``right_ft_sensor``, ``trunk``,
            ``right_thigh``, ``right_wrist``, ...) to URDF link.
        soles: Right and left soles.
        legs: Pitch chains of the right and left leg.
        standing_joints_rad: Joint angles of every posture that are not solved (arms) [rad].
        postures: The angles of ``stand``, ``bent`` and ``lift_start`` (within the joint limits).
        waist_pitch_joint: The joint that bends the trunk forward (the lumbar joint).
        arm_pitch_joints: Pitch joints (right, left) that turn back by the trunk's forward pitch
            so that the arms hang vertically: the shoulders' (JVRC-1, G1), or the elbows' where
            no shoulder joint pitches a hanging arm (Talos: the forearms hang).
        servo_gains: The position servos' gains per joint group (a simulation's config may
            override them).
        effort_limits_Nm: Torque limits per joint that replace the URDF's [N·m].
        lumbar_device: Where a lumbar device sits and how strong its muscles are; fitted from
            the body's dimensions when omitted (`fit_lumbar_device`).
        landmarks: Where the markers of the Plug-in-Gait-like set sit (retargeting's built-in
            landmarks, by Vicon's names); a marker map can name them.
        morph_segments: The morphing's segments: name to the joints whose placements one scale
            factor stretches (``thigh``: both knees).
    """

    name: str
    urdf: Path
    provider: str | None = None
    package_dirs: dict[str, Path] = Field(default_factory=dict)
    joint_groups: dict[str, tuple[str, ...]] = Field(default_factory=dict)
    frames: dict[str, str] = Field(default_factory=dict)
    soles: dict[str, SoleDescription] = Field(default_factory=dict)
    legs: dict[str, LegPitchChain] = Field(default_factory=dict)
    standing_joints_rad: dict[str, float] = Field(default_factory=dict)
    postures: dict[str, PostureAngles] = Field(default_factory=_jvrc1_postures)
    waist_pitch_joint: str | None = None
    arm_pitch_joints: tuple[str, ...] = ()
    servo_gains: dict[str, ServoGains] = Field(default_factory=dict)
    effort_limits_Nm: dict[str, float] = Field(default_factory=dict)
    lumbar_device: LumbarDeviceFit | None = None
    landmarks: dict[str, LandmarkPlacement] = Field(default_factory=dict)
    morph_segments: dict[str, tuple[str, ...]] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _every_posture_named(self) -> RobotDescription:
        missing = [name for name in POSTURE_NAMES if name not in self.postures]
        unknown = [name for name in self.postures if name not in POSTURE_NAMES]
        if missing or unknown:
            raise ValueError(
                f"postures must be exactly {', '.join(POSTURE_NAMES)}"
                + (f"; missing {', '.join(missing)}" if missing else "")
                + (f"; unknown {', '.join(unknown)}" if unknown else "")
            )
        for group in self.servo_gains:
            if group not in self.joint_groups:
                raise ValueError(f"servo_gains names group '{group}' that joint_groups lacks")
        for joint, limit in self.effort_limits_Nm.items():
            if not 0.0 < limit < float("inf"):
                raise ValueError(
                    f"effort_limits_Nm: '{joint}' needs a finite limit > 0, not {limit}"
                )
        return self


def generic_description(urdf: Path) -> RobotDescription:
    """A description of an arbitrary URDF: no groups, frames or soles, just the file.

    Args:
        urdf: The URDF file.

    Returns:
        A description named after the URDF's ``<robot name>``.
    """
    from exobench.robot.urdf import parse_urdf

    return RobotDescription(name=parse_urdf(urdf).get("name", urdf.stem), urdf=urdf)
