"""Configuration of the simulated devices; ``type`` selects the device."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field

from exobench.devices.faults import DeviceFault
from exobench.devices.schedule import SwitchSchedule
from exobench.io.config_file import StrictConfig

Vector3 = tuple[float, float, float]


class AttachmentConfig(StrictConfig):
    """A strap or pad: a spring-damper between a point of the device and a point of the robot.

    Attributes:
        stiffness_N_per_m: Stiffness across the strap [N/m].
        damping_Ns_per_m: Damping across the strap [N·s/m].
        axial_stiffness_N_per_m: Stiffness along the limb (thigh cuffs only: a pad slides) [N/m].
        axial_damping_Ns_per_m: Damping along the limb (thigh cuffs only) [N·s/m].
    """

    stiffness_N_per_m: float = Field(default=20000.0, gt=0)
    damping_Ns_per_m: float = Field(default=150.0, ge=0)
    axial_stiffness_N_per_m: float | None = Field(default=None, gt=0)
    axial_damping_Ns_per_m: float | None = Field(default=None, ge=0)


def _cuff() -> AttachmentConfig:
    return AttachmentConfig(
        stiffness_N_per_m=10000.0,
        damping_Ns_per_m=80.0,
        axial_stiffness_N_per_m=100.0,
        axial_damping_Ns_per_m=20.0,
    )


class LumbarFrameGeometry(StrictConfig):
    """Where the lumbar device sits (left side; the right one is mirrored).

    Points are in the robot's trunk link frame (``trunk`` role) or thigh link frame
    (``left_thigh``), with all joints at zero. Each one left out is the robot's fit: its
    description's ``lumbar_device``, else `fit_lumbar_device`'s from its body dimensions.

    Attributes:
        hinge_in_trunk_m: Left hinge centre, beside the hip [m].
        shoulder_anchor_in_trunk_m: Left shoulder strap on the back [m].
        back_pad_anchor_in_trunk_m: Back pad, on the spine [m].
        cuff_anchor_in_thigh_m: Thigh cuff, on the front of the thigh [m].
        frame_center_in_trunk_m: The back frame's centre of mass [m].
    """

    hinge_in_trunk_m: Vector3 | None = None
    shoulder_anchor_in_trunk_m: Vector3 | None = None
    back_pad_anchor_in_trunk_m: Vector3 | None = None
    cuff_anchor_in_thigh_m: Vector3 | None = None
    frame_center_in_trunk_m: Vector3 | None = None


class LumbarFrameConfig(StrictConfig):
    """The mechanism shared by the lumbar devices: back frame, two hinges, two thigh arms.

    Attributes:
        mass_kg: Total mass of the device [kg].
        arm_mass_fraction: Share of the mass in each thigh arm and cuff [-].
        trunk_attachment: Shoulder straps and back pad (three points on the trunk).
        thigh_attachment: Thigh cuffs (one point on each thigh, sliding along it).
        hinge_damping_Nms_per_rad: Viscous friction of each hinge [N·m·s/rad].
        geometry: Where it sits on the robot.
    """

    mass_kg: float = Field(default=5.0, gt=0, le=50)
    arm_mass_fraction: float = Field(default=0.12, gt=0, lt=0.5)
    trunk_attachment: AttachmentConfig = AttachmentConfig()
    thigh_attachment: AttachmentConfig = Field(default_factory=_cuff)
    hinge_damping_Nms_per_rad: float = Field(default=0.05, ge=0)
    geometry: LumbarFrameGeometry = LumbarFrameGeometry()


class McKibbenConfig(StrictConfig):
    """One McKibben muscle per side, pulling a lever on the thigh arm.

    The defaults size the device for JVRC-1: at 0.3 MPa it carries the trunk with 2 kg at each
    wrist along the built-in lift (52° waist bend to upright) with 3–7 N·m to spare at the waist
    (the lever points back and up so that the moment arm is largest when bent), as a lift needs.
    The diameter, left out, is the robot's fit (its description's ``lumbar_device``, else sized
    to its waist's gravity torque by `fit_lumbar_device`): 32 mm on JVRC-1.

    The muscle runs from an anchor on the back frame, ``length_above_lever_m`` above the lever
    tip (at hinge angle 0), to the tip of a lever of radius ``lever_radius_m`` rigid with the arm.
    Flexing the hinge stretches the muscle, so that pressure pulls the trunk back up.

    Attributes:
        diameter_m: Nominal diameter ``D₀`` [m].
        braid_angle_deg: Braid angle ``α₀`` [deg].
        contraction_at_zero: Contraction ``ε`` with the hinge at 0 (thigh parallel to trunk) [-].
        lever_radius_m: Lever radius [m].
        lever_angle_rad: Lever direction at hinge angle 0, from straight back, upward positive
            [rad].
        length_above_lever_m: Height of the upper anchor above the lever tip at hinge 0 [m].
    """

    diameter_m: float | None = Field(default=None, gt=0, le=0.2)
    braid_angle_deg: float = Field(default=20.0, gt=5, lt=54.7)
    contraction_at_zero: float = Field(default=0.35, ge=0, lt=0.5)
    lever_radius_m: float = Field(default=0.04, gt=0, le=0.2)
    lever_angle_rad: float = Field(default=1.45, ge=-math.pi / 2, le=math.pi / 2)
    length_above_lever_m: float = Field(default=0.30, gt=0.05, le=1.0)


class PneumaticLumbarConfig(StrictConfig):
    """A Muscle-Suit-like active lumbar exoskeleton.

    Attributes:
        type: ``pneumatic-lumbar``.
        frame: The mechanism.
        muscle: The McKibben muscles.
        supply_pressure_MPa: Air supply [MPa].
        target_pressure_MPa: Regulated pressure with the valve open [MPa] (thesis: 0.3).
        fill_time_constant_s: Pressure time constant while filling [s].
        vent_time_constant_s: Pressure time constant while venting [s].
        schedule: When the valve opens and closes (unknown to any controller).
        faults: Faults injected while it is worn (`exobench.devices.faults`), unknown to any
            controller.
    """

    type: Literal["pneumatic-lumbar"] = "pneumatic-lumbar"
    frame: LumbarFrameConfig = LumbarFrameConfig()
    muscle: McKibbenConfig = McKibbenConfig()
    supply_pressure_MPa: float = Field(default=0.5, ge=0, le=1.0)
    target_pressure_MPa: float = Field(default=0.3, ge=0, le=1.0)
    fill_time_constant_s: float = Field(default=0.4, gt=0)
    vent_time_constant_s: float = Field(default=0.6, gt=0)
    schedule: SwitchSchedule = SwitchSchedule()
    faults: tuple[DeviceFault, ...] = ()


class PassiveElasticConfig(StrictConfig):
    """A passive back-support device: springs at the hinges that engage beyond a flexion angle.

    Hinge extension torque ``τ = min(k (φ − φ₀), τ_max)`` for ``φ > φ₀``, else 0.

    Attributes:
        type: ``passive-elastic``.
        frame: The mechanism.
        stiffness_Nm_per_rad: Spring rate per hinge [N·m/rad].
        engage_angle_rad: Flexion at which the spring engages [rad].
        max_torque_Nm: Torque at which the spring saturates, per hinge [N·m].
    """

    type: Literal["passive-elastic"] = "passive-elastic"
    frame: LumbarFrameConfig = LumbarFrameConfig(mass_kg=2.5)
    stiffness_Nm_per_rad: float = Field(default=40.0, ge=0)
    engage_angle_rad: float = Field(default=0.4, ge=0, le=2.5)
    max_torque_Nm: float = Field(default=30.0, ge=0)


class TorquePoint(StrictConfig):
    """One point of a torque profile.

    Attributes:
        time_s: Time [s].
        torque_Nm: Extension torque (lifts the trunk) [N·m].
    """

    time_s: float = Field(ge=0)
    torque_Nm: float


class IdealTorqueConfig(StrictConfig):
    """A massless, pure torque couple between the trunk and the thighs, for tests.

    The trunk receives ``−τ`` about its lateral (y) axis and each thigh ``+τ/2`` about the same
    axis; ``τ`` follows the profile (linear between points, constant beyond).

    Attributes:
        type: ``ideal-torque``.
        profile: The extension torque over time.
    """

    type: Literal["ideal-torque"] = "ideal-torque"
    profile: tuple[TorquePoint, ...] = (TorquePoint(time_s=0.0, torque_Nm=0.0),)


DeviceConfig = Annotated[
    PneumaticLumbarConfig | PassiveElasticConfig | IdealTorqueConfig,
    Field(discriminator="type"),
]
DEVICE_TYPES = ("pneumatic-lumbar", "passive-elastic", "ideal-torque")
