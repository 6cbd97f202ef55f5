"""`SensorFallDetector`: a fall or a divergence told from the robot's own sensors.

A real robot has no simulator to ask whether its base dropped. It knows it fell when:
- its base tilts further from the vertical than it started by more than a limit: the tilt is
  the angle between the IMU's z axis (the base's up axis) and the direction of gravity in the
  IMU frame, carried by the gyro and pulled towards the accelerometer's reading (a
  complementary filter, the standard attitude estimate of a humanoid's IMU). A lift may start
  with the pelvis pitched forward by most of a radian and rise from there: only tilting beyond
  the start's tilt is a fall, as with the simulator's truth (`sim/fall_detection.py`);
- its feet stop carrying it: the soles' vertical loads sum to less than a share of its weight
  for a while (it lies on the floor, or only other links touch it);
- a joint's torque sits at its limit for a while (the servo can no longer hold it: divergence).
Any of them is latched with its time and reason.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from exobench.io.config_file import StrictConfig
from exobench.robot.interface import FallVerdict, Sensors

G = 9.81


class FallDetectorConfig(StrictConfig):
    """Thresholds of the fall detector.

    Attributes:
        max_tilt_rad: Largest tilt of the base from the vertical beyond its tilt at the start
            [rad].
        attitude_gain_per_s: Pull of the gravity estimate towards the accelerometer [1/s].
        min_foot_load_share: Least share of the weight the soles must carry [-].
        foot_load_window_s: How long they may carry less before it is a fall [s].
        saturation_share: Share of a joint's effort limit that counts as at the limit [-].
        saturation_window_s: How long a joint may stay at its limit before it is a divergence
            [s].
    """

    max_tilt_rad: float = Field(default=0.6, gt=0.0, lt=np.pi)
    attitude_gain_per_s: float = Field(default=0.5, ge=0.0)
    min_foot_load_share: float = Field(default=0.3, ge=0.0, lt=1.0)
    foot_load_window_s: float = Field(default=0.2, gt=0.0)
    saturation_share: float = Field(default=0.999, gt=0.0, le=1.0)
    saturation_window_s: float = Field(default=0.25, gt=0.0)


class SensorFallDetector:
    """Watches the IMU, the foot loads and the joint torques for a fall.

    Args:
        weight_N: The robot's weight with what it carries [N] (0: a robot on a stand, whose
            soles carry nothing; only its attitude and torques are watched).
        effort_limits_Nm: Each joint's torque limit [N·m].
        joint_names: The joints' names (for the reason).
        config: Thresholds.
    """

    def __init__(
        self,
        weight_N: float,
        effort_limits_Nm: NDArray[np.float64],
        joint_names: tuple[str, ...],
        config: FallDetectorConfig | None = None,
    ) -> None:
        self.weight_N = float(weight_N)
        self.effort_limits_Nm = np.asarray(effort_limits_Nm, dtype=float)
        self.joint_names = joint_names
        self.config = config or FallDetectorConfig()
        self.verdict = FallVerdict(False)
        self._up = (0.0, 0.0, 1.0)
        self._start_tilt_rad = 0.0
        self._time_s = 0.0
        self._unloaded_since: float | None = None
        self._saturated_since = np.full(self.effort_limits_Nm.size, np.nan)
        self._any_saturated = False
        self._limits_at_share = self.config.saturation_share * self.effort_limits_Nm

    @property
    def up(self) -> NDArray[np.float64]:
        """The estimated up direction (against gravity) in the IMU frame [-]."""
        return np.array(self._up)

    @property
    def tilt_rad(self) -> float:
        """The base's tilt from the vertical: its z axis against the estimated up [rad]."""
        return math.acos(min(max(self._up[2], -1.0), 1.0))

    @property
    def tilt_beyond_start_rad(self) -> float:
        """How much further from the vertical the base is than it was at the start [rad]."""
        return self.tilt_rad - self._start_tilt_rad

    def reset(self, sensors: Sensors) -> None:
        """Start from the current reading: its gravity direction gives the start's tilt."""
        self._up = _direction(sensors.accelerometer_m_s2.tolist(), self._up)
        self._start_tilt_rad = self.tilt_rad
        self._time_s = sensors.time_s
        self._unloaded_since = None
        self._saturated_since[:] = np.nan
        self._any_saturated = False
        self.verdict = FallVerdict(False)

    def step(self, sensors: Sensors) -> FallVerdict:
        """Take a reading; the verdict (latched at the first detection)."""
        return self.step_values(
            sensors.time_s,
            sensors.gyro_rad_s.tolist(),
            sensors.accelerometer_m_s2.tolist(),
            sum(float(w.force_N[2]) for w in sensors.foot_wrenches.values()),
            self.joints_at_limit(sensors.joint_torques_Nm),
        )

    def joints_at_limit(self, joint_torques_Nm: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which joints read at least ``saturation_share`` of their limit (a reading or rows)."""
        at_limit: NDArray[np.bool_] = np.abs(joint_torques_Nm) >= self._limits_at_share
        return at_limit

    def step_values(
        self,
        time_s: float,
        gyro_rad_s: list[float],
        accelerometer_m_s2: list[float],
        foot_load_N: float,
        at_limit: NDArray[np.bool_] | None,
    ) -> FallVerdict:
        """`step` on a reading's values (a row of a sensor table, say).

        Args:
            time_s: The reading's time [s].
            gyro_rad_s: The IMU's angular velocity, three floats [rad/s].
            accelerometer_m_s2: Its specific force, three floats [m/s²].
            foot_load_N: The soles' vertical forces summed (sole by sole, in order) [N].
            at_limit: `joints_at_limit` of the reading's torques (None: no joint is).

        Returns:
            The verdict (latched at the first detection).
        """
        c = self.config
        t = time_s
        dt = max(t - self._time_s, 0.0)
        self._time_s = t
        # Gravity is fixed in the world: in the rotating IMU frame it turns by −ω × up. On
        # 3-vectors, Python floats are faster than NumPy calls (this runs every control step).
        u0, u1, u2 = self._up
        g0, g1, g2 = gyro_rad_s
        up = [
            u0 - dt * (g1 * u2 - g2 * u1),
            u1 - dt * (g2 * u0 - g0 * u2),
            u2 - dt * (g0 * u1 - g1 * u0),
        ]
        a0, a1, a2 = accelerometer_m_s2
        norm = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        if 0.5 * G < norm < 1.5 * G:
            gain = min(c.attitude_gain_per_s * dt, 1.0)
            up = [
                up[0] + gain * (a0 / norm - up[0]),
                up[1] + gain * (a1 / norm - up[1]),
                up[2] + gain * (a2 / norm - up[2]),
            ]
        self._up = _direction(up, self._up)
        if self.verdict.fell:
            return self.verdict
        if self.tilt_beyond_start_rad > c.max_tilt_rad:
            self._fall(t, f"the IMU tilted {self.tilt_rad:.2f} rad from the vertical")
            return self.verdict
        load = foot_load_N
        if self.weight_N > 0.0 and load < c.min_foot_load_share * self.weight_N:
            if self._unloaded_since is None:
                self._unloaded_since = t
            elif t - self._unloaded_since >= c.foot_load_window_s:
                share = load / self.weight_N
                self._fall(t, f"the soles carried {100 * share:.0f} % of the weight")
                return self.verdict
        else:
            self._unloaded_since = None
        since = self._saturated_since
        if at_limit is None or not at_limit.any():
            if self._any_saturated:
                since.fill(np.nan)
                self._any_saturated = False
            return self.verdict
        self._any_saturated = True
        since[~at_limit] = np.nan
        since[at_limit & np.isnan(since)] = t
        # A joint not at its limit holds NaN, which compares false.
        held = np.flatnonzero(t - since >= c.saturation_window_s)
        if held.size:
            joint = self.joint_names[int(held[0])]
            self._fall(t, f"joint {joint} stayed at its torque limit")
        return self.verdict

    def _fall(self, time_s: float, reason: str) -> None:
        self.verdict = FallVerdict(True, time_s, reason)


def _direction(
    vector: list[float], fallback: tuple[float, float, float]
) -> tuple[float, float, float]:
    x, y, z = vector
    norm = math.sqrt(x * x + y * y + z * z)
    if not math.isfinite(norm) or norm == 0.0:
        return fallback
    return (x / norm, y / norm, z / norm)
