"""`BaseStateEstimator`: the floating base's pose and velocity from the IMU and the stance legs.

The contact observer needs the whole state ``(q, v)`` of the floating-base model, and a robot
measures only its joints. The base's orientation comes from the IMU: the gyro integrated on
SO(3), its roll and pitch pulled towards the accelerometer's gravity direction (a complementary
filter, as `SensorFallDetector` does for the tilt alone); yaw is the gyro's. The accelerometer
reads the specific force ``Rᵀ(a − g)``, so the acceleration ``a`` of its own point, taken from
the leg odometry below (the world velocity of the point, differenced over the period), is
removed before its direction is read: a moving base's acceleration turned the pull otherwise
(0.1° of tilt during the lift, 1 N of the robot's weight in the base force the contacts are
found from). The pull's low gain averages the differencing's noise away: what it integrates
is the velocity's change.

The base's position and velocity come from the legs whose soles carry weight (leg odometry): a
loaded sole does not move, so with the sole's position ``p_f(q)`` and Jacobian ``J_f(q)``
relative to the base,

    p_base = p_sole − R p_f(q),        v_base = −ω × p_f(q) − J_f(q) q̇        (base axes),

averaged over the stance soles by their loads. A sole that lifts is re-anchored where it is when
it lands again. The world frame is set at `reset`: gravity along −z, yaw 0, the origin on the
floor between the soles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field

from exobench.errors import RobotModelError
from exobench.io.config_file import StrictConfig
from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

G = 9.81


class BaseStateConfig(StrictConfig):
    """How the base state is estimated.

    Attributes:
        attitude_gain_per_s: Pull of roll and pitch towards the accelerometer [1/s].
        remove_acceleration: Take the accelerometer point's own acceleration (from the leg
            odometry) out of its reading before the pull.
        stance_share: A sole carrying more than this share of the weight is in stance [-].
    """

    attitude_gain_per_s: float = Field(default=0.5, ge=0.0)
    remove_acceleration: bool = True
    stance_share: float = Field(default=0.1, gt=0.0, lt=1.0)


@dataclass(frozen=True)
class BaseState:
    """The floating-base model's state, as estimated.

    Attributes:
        q: Configuration (base position [m], quaternion xyzw, joint angles [rad]).
        v: Velocity (base linear and angular velocity in base axes [m/s, rad/s], joint
            velocities [rad/s]): Pinocchio's free-flyer convention.
        stance: The sides whose soles carry weight.
    """

    q: FloatArray
    v: FloatArray
    stance: tuple[str, ...]

    @property
    def rotation(self) -> FloatArray:
        """The base's orientation, world from base [-]."""
        return np.asarray(pin.Quaternion(self.q[3:7]).toRotationMatrix())


def _align(a: FloatArray, b: FloatArray) -> FloatArray:
    """The smallest rotation that turns unit vector ``a`` onto unit vector ``b``."""
    # On Python floats: NumPy's calls on 3-vectors cost microseconds each, every reading.
    (ax, ay, az), (bx, by, bz) = a.tolist(), b.tolist()
    axis = (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)  # a × b
    s = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
    c = ax * bx + ay * by + az * bz
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.asarray(pin.exp3(np.array([np.pi, 0.0, 0.0])))
    angle = math.atan2(s, c) / s
    return np.asarray(pin.exp3(np.array(axis) * angle))


def _load_mean(loads: dict[str, float], values: dict[str, FloatArray], total: float) -> FloatArray:
    """``Σ load · value / Σ load`` over the stance soles, summed in their order."""
    mean = None
    for side, load in loads.items():
        term = load * values[side]
        mean = term if mean is None else mean + term
    assert mean is not None
    return np.asarray(mean / total)


class BaseStateEstimator:
    """Estimates the base's pose and velocity from the IMU, the encoders and the foot loads.

    Args:
        robot: The robot model (free-flyer base; its loads count in the weight).
        config: Gains and the stance threshold.
    """

    def __init__(self, robot: RobotModel, config: BaseStateConfig | None = None) -> None:
        self.robot = robot
        self.config = config or BaseStateConfig()
        model = robot.pinocchio
        self.data = model.createData()
        imu = model.frames[robot.frame_id(robot.frame_name("imu_gyrometer"))]
        base = model.frames[robot.frame_id(robot.frame_name("base"))]
        if imu.parentJoint != base.parentJoint:
            raise RobotModelError(
                f"{robot.description.name}'s IMU is not on its base link",
                hint="the base state reads the gyro as the base's angular velocity",
            )
        # The IMU's axes in the base's: its readings turned into base axes.
        self.imu_in_base = (base.placement.inverse() * imu.placement).rotation
        where = (
            model.frames[robot.frame_id(robot.frame_name("imu_accelerometer"))]
            if "imu_accelerometer" in robot.description.frames
            else imu
        )
        # The accelerometer's point in base axes: its velocity is the base's plus ω × r.
        self.accelerometer_in_base = (base.placement.inverse() * where.placement).translation
        self._accelerometer_velocity = np.zeros(3)
        self.soles = {side: robot.frame_id(f"{side}_sole") for side in robot.soles}
        self.weight_N = robot.total_mass_kg * G
        self._stance_N = self.config.stance_share * self.weight_N
        self.rotation = np.eye(3)
        self.anchors: dict[str, FloatArray] = {}
        self.state = BaseState(pin.neutral(model), np.zeros(model.nv), ())
        self._time_s = 0.0
        self._q = self.robot.configuration(np.zeros(robot.n_joints))
        self._v = np.zeros(model.nv)

    def _relative_soles(
        self, joints: FloatArray, velocities: FloatArray
    ) -> dict[str, tuple[FloatArray, FloatArray]]:
        """Each sole's position [m] and linear velocity [m/s] relative to the base, base axes."""
        model, data = self.robot.pinocchio, self.data
        if joints.shape != velocities.shape or joints.shape != (self.robot.n_joints,):
            raise RobotModelError(
                f"expected {self.robot.n_joints} joint positions and velocities, got shapes "
                f"{joints.shape} and {velocities.shape}"
            )
        q, v = self._q, self._v  # the base at the origin, at rest: only the joints change
        q[model.nq - joints.size :] = joints
        v[model.nv - velocities.size :] = velocities
        pin.forwardKinematics(model, data, q, v)
        out = {}
        for side, frame in self.soles.items():
            position = pin.updateFramePlacement(model, data, frame).translation.copy()
            velocity = pin.getFrameVelocity(
                model, data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
            ).linear.copy()
            out[side] = (position, velocity)
        return out

    def _stance(self, sensors: Sensors) -> dict[str, float]:
        """The soles carrying more than the stance share of the weight: their loads [N]."""
        threshold = self._stance_N
        stance = {}
        for side, wrench in sensors.foot_wrenches.items():
            load = float(wrench.force_N[2])
            if load > threshold and side in self.soles:
                stance[side] = load
        return stance

    def reset(self, sensors: Sensors) -> BaseState:
        """Set the world from the first reading: gravity down, yaw 0, origin between the soles."""
        self._time_s = sensors.time_s
        up = self.imu_in_base @ np.asarray(sensors.accelerometer_m_s2, dtype=float)
        up = up / np.linalg.norm(up) if np.linalg.norm(up) > 1e-6 else np.array([0.0, 0.0, 1.0])
        self.rotation = _align(up, np.array([0.0, 0.0, 1.0]))
        joints = np.asarray(sensors.joint_positions_rad, dtype=float)
        soles = self._relative_soles(joints, np.zeros_like(joints))
        middle = np.mean([self.rotation @ p for p, _ in soles.values()], axis=0)
        position = -middle
        position[2] = -min(float((self.rotation @ p)[2]) for p, _ in soles.values())
        self.anchors = {side: position + self.rotation @ p for side, (p, _) in soles.items()}
        self._accelerometer_velocity = np.zeros(3)
        return self._assemble(sensors, position, np.zeros(3), tuple(self._stance(sensors)))

    def step(self, sensors: Sensors) -> BaseState:
        """Take a reading; the state at its time."""
        c = self.config
        dt = max(sensors.time_s - self._time_s, 0.0)
        self._time_s = sensors.time_s
        omega = self.imu_in_base @ np.asarray(sensors.gyro_rad_s, dtype=float)
        rotation = self.rotation @ np.asarray(pin.exp3(omega * dt))
        spin = pin.skew(omega)  # ω ×
        joints = np.asarray(sensors.joint_positions_rad, dtype=float)
        velocities = np.asarray(sensors.joint_velocities_rad_s, dtype=float)
        soles = self._relative_soles(joints, velocities)
        stance = self._stance(sensors)
        if stance:
            total = sum(stance.values())
            linear = _load_mean(
                stance, {side: -spin @ soles[side][0] - soles[side][1] for side in stance}, total
            )
        else:  # in the air (a fall): no leg to tell the velocity
            linear = self.state.v[:3].copy()
        specific = self.imu_in_base @ np.asarray(sensors.accelerometer_m_s2, dtype=float)
        # The accelerometer's point's world velocity; its change over the period is ``a``.
        point = rotation @ (linear + spin @ self.accelerometer_in_base)
        if c.remove_acceleration and stance and dt > 0:
            specific = specific - rotation.T @ ((point - self._accelerometer_velocity) / dt)
        self._accelerometer_velocity = point
        norm = math.sqrt(float(specific @ specific))  # np.linalg.norm's own sum, sooner
        if 0.5 * G < norm < 1.5 * G and c.attitude_gain_per_s > 0:
            # Turn the measured up (world axes) a share of the way onto the vertical.
            measured = rotation @ (specific / norm)
            correction = _align(measured, np.array([0.0, 0.0, 1.0]))
            share = min(c.attitude_gain_per_s * dt, 1.0)
            rotation = np.asarray(pin.exp3(share * pin.log3(correction))) @ rotation
        self.rotation = rotation
        if stance:
            position = _load_mean(
                stance,
                {side: self.anchors[side] - rotation @ soles[side][0] for side in stance},
                total,
            )
        else:  # keep the last position
            position = self.state.q[:3].copy()
        # Soles in the air follow the leg; they anchor where they land.
        for side, (relative, _) in soles.items():
            if side not in stance:
                self.anchors[side] = position + rotation @ relative
        return self._assemble(
            sensors, np.asarray(position), np.asarray(linear), tuple(stance), omega
        )

    def _assemble(
        self,
        sensors: Sensors,
        position: FloatArray,
        linear: FloatArray,
        stance: tuple[str, ...],
        omega: FloatArray | None = None,
    ) -> BaseState:
        quaternion = pin.Quaternion(self.rotation).coeffs()
        # What `RobotModel.configuration` assembles (the readings' shapes checked by the soles').
        q = np.concatenate([position, quaternion, sensors.joint_positions_rad])
        spin = omega if omega is not None else np.zeros(3)
        v = np.concatenate([linear, spin, sensors.joint_velocities_rad_s])
        self.state = BaseState(q, v, stance)
        return self.state
