"""`ContactProbe`: a push or pull on a chosen link, at a chosen point, with a force profile.

The contact estimator (METHOD.md Chapter 3) must find who touches the robot, where and how hard
from the robot's own sensors. The probe is that touch in the simulated world: a force on one link
at a point fixed in the link, along a direction fixed in the world or turning about the vertical
(the thesis's pull in a moving direction), its magnitude following a profile. Its truth, every
physics step, is where it acted, with what force, and the generalized force it put on the robot
(``J_pᵀ F``), which the estimator's results are checked against.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING, Literal

import mujoco
import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator, model_validator

from exobench.devices.generalized_force import to_pinocchio_generalized
from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice

if TYPE_CHECKING:
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]


class ForcePoint(StrictConfig):
    """One point of a probe's force profile.

    Attributes:
        time_s: Time [s].
        force_N: Magnitude of the force [N].
    """

    time_s: float = Field(ge=0.0)
    force_N: float = Field(ge=0.0, le=1000.0)


def held_profile(
    start_s: float, end_s: float, force_N: float, ramp_s: float = 0.1
) -> tuple[ForcePoint, ...]:
    """A force ramped up over ``ramp_s`` from ``start_s``, held, and ramped down from ``end_s``.

    The times are rounded to the nanosecond, so that ``1.3 + 0.1`` is the 1.4 a config file says.
    """
    return (
        ForcePoint(time_s=0.0, force_N=0.0),
        ForcePoint(time_s=start_s, force_N=0.0),
        ForcePoint(time_s=round(start_s + ramp_s, 9), force_N=force_N),
        ForcePoint(time_s=end_s, force_N=force_N),
        ForcePoint(time_s=round(end_s + ramp_s, 9), force_N=0.0),
    )


class ContactProbeConfig(StrictConfig):
    """A probe that touches the robot.

    Attributes:
        name: Its name (in the truth's columns).
        link: The link it touches (a URDF link, or a frame role such as ``trunk``).
        point_in_link_m: Where, in the link's frame [m].
        direction: The force's direction at ``t = 0`` (normalized; towards the robot for a
            push, away for a pull), in world axes or the link's (``direction_in``).
        direction_in: ``world``: the direction stays fixed in the world (the thesis's pulls);
            ``link``: it moves with the link (a push that stays a push while the robot moves).
        turn_deg_per_s: Rate at which the direction turns about the world's vertical [°/s]
            (``direction_in: world`` only).
        profile: The force's magnitude over time (linear between points, constant beyond).
    """

    name: str = Field(default="probe", pattern=r"^[A-Za-z0-9_]{1,30}$")
    link: str
    point_in_link_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    direction_in: Literal["world", "link"] = "world"
    turn_deg_per_s: float = 0.0
    profile: tuple[ForcePoint, ...] = Field(min_length=1)

    @field_validator("direction")
    @classmethod
    def _not_zero(cls, value: tuple[float, float, float]) -> tuple[float, float, float]:
        if math.hypot(*value) < 1e-9:
            raise ValueError("a direction needs a non-zero length")
        return value

    @model_validator(mode="after")
    def _turn_in_world(self) -> ContactProbeConfig:
        if self.direction_in == "link" and self.turn_deg_per_s != 0.0:
            raise ValueError("turn_deg_per_s turns a direction fixed in the world, not the link's")
        return self

    @field_validator("profile")
    @classmethod
    def _in_time_order(cls, value: tuple[ForcePoint, ...]) -> tuple[ForcePoint, ...]:
        times = [p.time_s for p in value]
        if any(b <= a for a, b in itertools.pairwise(times)):
            raise ValueError("profile times must increase")
        return value


class ContactProbe(SimulatedDevice):
    """The probe in the MuJoCo scene (no bodies of its own: a force applied to the link).

    Args:
        robot: The robot it touches.
        config: Where, along which direction and how hard.
    """

    name = "contact-probe"

    def __init__(self, robot: RobotModel, config: ContactProbeConfig) -> None:
        super().__init__(robot)
        self.config = config
        # Several probes at once: each one's truth columns carry its own name.
        self.name = config.name
        # A URDF link by name, else a frame role of the robot description ("trunk").
        self.link: str = (
            config.link
            if robot.pinocchio.existFrame(config.link)
            else robot.frame_name(config.link)
        )
        self.point_in_link = np.asarray(config.point_in_link_m, dtype=float)
        direction = np.asarray(config.direction, dtype=float)
        self.direction = direction / np.linalg.norm(direction)
        self.times = np.array([p.time_s for p in config.profile])
        self.magnitudes = np.array([p.force_N for p in config.profile])
        self.force_N = np.zeros(3)
        self.point_m = np.zeros(3)

    @property
    def state_columns(self) -> list[str]:
        """The force [N] and the point it acts at [m], in world axes."""
        n = self.config.name
        return [*(f"{n}_f{a}_N" for a in "xyz"), *(f"{n}_p{a}_m" for a in "xyz")]

    def state_row(self) -> FloatArray:
        """Values of `state_columns`."""
        return np.concatenate([self.force_N, self.point_m])

    def force_at(self, time_s: float, rotation: FloatArray | None = None) -> FloatArray:
        """The force at ``time_s``, world axes [N].

        Args:
            time_s: The time [s].
            rotation: The link's orientation (world from link), for a direction in its frame.
        """
        magnitude = float(np.interp(time_s, self.times, self.magnitudes))
        if self.config.direction_in == "link":
            if rotation is None:
                raise ValueError("a direction in the link's frame needs the link's orientation")
            moved: FloatArray = magnitude * (rotation @ self.direction)
            return moved
        angle = math.radians(self.config.turn_deg_per_s) * max(time_s, 0.0)
        c, s = math.cos(angle), math.sin(angle)
        d = self.direction
        turned = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]])
        force: FloatArray = magnitude * turned
        return force

    def bind(self, scene: Scene) -> None:
        """Resolve the link's body."""
        super().bind(scene)
        self.body = scene.model.body(self.link).id
        self._qfrc = np.zeros(scene.model.nv)

    def reset(self, data: mujoco.MjData) -> None:
        """Nothing to put on."""
        self.force_N = np.zeros(3)
        self.point_m = (
            data.xpos[self.body] + data.xmat[self.body].reshape(3, 3) @ self.point_in_link
        )

    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Apply the force at the point for one physics step."""
        rotation = data.xmat[self.body].reshape(3, 3)
        self.force_N = self.force_at(float(data.time), rotation)
        self.point_m = data.xpos[self.body] + rotation @ self.point_in_link
        self._qfrc[:] = 0.0
        mujoco.mj_applyFT(
            self.scene.model, data, self.force_N, np.zeros(3), self.point_m, self.body, self._qfrc
        )
        data.qfrc_applied += self._qfrc
        self.robot_force = to_pinocchio_generalized(self.scene, self._qfrc, data.qpos)
        # All of it comes from outside the robot.
        self.actuator_force = self.robot_force.copy()
