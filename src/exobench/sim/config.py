"""Configuration of the simulated world: time steps, servos, joint dynamics, contacts, noise."""

from __future__ import annotations

from pydantic import Field, model_validator

from exobench.io.config_file import MAX_SEED, StrictConfig
from exobench.robot.servo_gains import ServoGains


class ServoConfig(StrictConfig):
    """High-gain joint position servos, saturated at the robot's effort limits.

    The gains of a joint come from ``joints`` if it is listed there, else from the first group in
    ``groups`` that contains it, else from the robot description's ``servo_gains`` (the robot's
    own, HRP-4-like on JVRC-1), else from ``default``.

    Attributes:
        default: Gains of joints in no group with gains.
        groups: Gains per joint group of the robot description, over the description's own.
        joints: Gains per joint, overriding the groups.
    """

    default: ServoGains = ServoGains(kp_Nm_per_rad=1000.0, kd_Nms_per_rad=10.0)
    groups: dict[str, ServoGains] = Field(default_factory=dict)
    joints: dict[str, ServoGains] = Field(default_factory=dict)


class JointDynamics(StrictConfig):
    """Passive dynamics of one joint as MuJoCo models it.

    Attributes:
        armature_kgm2: Reflected rotor inertia [kg·m²].
        damping_Nms_per_rad: Viscous damping [N·m·s/rad].
        frictionloss_Nm: Dry (Coulomb) friction [N·m].
    """

    armature_kgm2: float = Field(default=0.1, ge=0)
    damping_Nms_per_rad: float = Field(default=0.5, ge=0)
    frictionloss_Nm: float = Field(default=0.0, ge=0)


class JointDynamicsConfig(StrictConfig):
    """Joint dynamics for all joints, with per-joint overrides.

    Attributes:
        default: Dynamics of every joint not listed in ``joints``.
        joints: Dynamics per joint name.
    """

    default: JointDynamics = JointDynamics()
    joints: dict[str, JointDynamics] = Field(default_factory=dict)

    def of(self, joint: str) -> JointDynamics:
        """The dynamics of ``joint``: its own where listed, else the default."""
        return self.joints.get(joint, self.default)


class ContactConfig(StrictConfig):
    """Foot–floor contact.

    Attributes:
        friction: Sliding friction coefficient between soles and floor.
        sole_thickness_m: Thickness of the box that models each sole [m].
    """

    friction: float = Field(default=1.0, gt=0)
    sole_thickness_m: float = Field(default=0.01, gt=0)


class NoiseConfig(StrictConfig):
    """Additive white Gaussian sensor noise (standard deviations; 0 switches a channel off).

    Attributes:
        seed: Seed of the noise generator; the same seed gives the same noise.
        encoder_rad: Joint position noise [rad].
        joint_velocity_rad_s: Joint velocity noise [rad/s].
        joint_torque_Nm: Joint torque ("current sensor") noise [N·m].
        force_N: Foot F/T force noise [N].
        moment_Nm: Foot F/T moment noise [N·m].
        gyro_rad_s: Base gyro noise [rad/s].
        accelerometer_m_s2: Base accelerometer noise [m/s²].
    """

    seed: int = Field(default=0, ge=0, le=MAX_SEED)
    encoder_rad: float = Field(default=0.0, ge=0)
    joint_velocity_rad_s: float = Field(default=0.0, ge=0)
    joint_torque_Nm: float = Field(default=0.0, ge=0)
    force_N: float = Field(default=0.0, ge=0)
    moment_Nm: float = Field(default=0.0, ge=0)
    gyro_rad_s: float = Field(default=0.0, ge=0)
    accelerometer_m_s2: float = Field(default=0.0, ge=0)


class TorqueSensingConfig(StrictConfig):
    """How the joint torques are sensed: from the motor current, as on HRP-4 (no torque sensors).

    The reading is the motor's torque, ``K_t N i``: what the joint's friction (the gear's Coulomb
    and viscous friction, `JointDynamics.frictionloss_Nm` and ``damping_Nms_per_rad`` in the
    plant) takes from it never reaches the reading, which is therefore off the torque the link
    receives by that friction. On top of it, per joint, a constant offset of the current
    amplifier and the quantization of the current ADC.

    Attributes:
        bias_Nm: Standard deviation of each joint's constant offset [N·m]; the offsets belong to
            the robot (drawn once from the noise seed), so every run of an evaluation sees the
            same ones.
        quantization_Nm: Resolution of the reading (its least significant bit) [N·m]; 0: none.
    """

    bias_Nm: float = Field(default=0.0, ge=0)
    quantization_Nm: float = Field(default=0.0, ge=0)


class SimConfig(StrictConfig):
    """The simulated world.

    Attributes:
        physics_dt_s: Physics time step [s].
        control_period_s: Control period: one `read`/`command` cycle [s]; a multiple of the
            physics step.
        fixed_base: Fix the robot's base to the world (robot on a stand).
        base_height_m: Height of the fixed base above the floor [m] (fixed base only).
        servo: Joint position servos.
        joints: Joint dynamics.
        contact: Foot–floor contact.
        noise: Sensor noise.
        torque_sensing: How joint torques are sensed (offsets, resolution).
        settle_s: Pre-settled start: for this long before ``t = 0`` the servos hold the start
            posture with the loads and devices on (no device switched), starting from that
            posture sagged by the torques that hold it, so that no settling transient reaches
            ``t ≥ 0``; nothing of it is logged [s] (0: start at rest in the posture itself).
    """

    physics_dt_s: float = Field(default=0.001, gt=0, le=0.01)
    control_period_s: float = Field(default=0.005, gt=0)
    fixed_base: bool = False
    base_height_m: float = Field(default=1.2, gt=0)
    servo: ServoConfig = ServoConfig()
    joints: JointDynamicsConfig = JointDynamicsConfig()
    contact: ContactConfig = ContactConfig()
    noise: NoiseConfig = NoiseConfig()
    torque_sensing: TorqueSensingConfig = TorqueSensingConfig()
    settle_s: float = Field(default=1.0, ge=0.0, le=10.0)

    @model_validator(mode="after")
    def _period_is_multiple_of_step(self) -> SimConfig:
        ratio = self.control_period_s / self.physics_dt_s
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(
                f"control_period_s ({self.control_period_s}) must be a whole multiple of "
                f"physics_dt_s ({self.physics_dt_s})"
            )
        return self

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return round(self.control_period_s / self.physics_dt_s)
