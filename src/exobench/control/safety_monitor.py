"""`SafetyMonitor`: holds the tracker where it is when the assisted joint or the path runs away.

A device can fail in use (a valve stuck open keeps pushing the trunk up; a slipping strap lets
the frame swing). The tracker cannot tell a fault from a strong assist, so a monitor beside it
watches two things any robot can measure: the assisted joint's torque against its effort limit,
and the path speed. When either runs past its limit for a few control periods (one noisy reading
is no reason to stop), the monitor holds the robot at the path parameter it had reached, and
keeps holding it for the rest of the run; the time and the reason are kept for the verdict.
"""

from __future__ import annotations

from typing import Protocol

from pydantic import Field

from exobench.control.controller import PathFollower
from exobench.control.path_command import PathCommand
from exobench.errors import SimulationError
from exobench.io.config_file import StrictConfig
from exobench.robot.interface import JointCommand, Sensors


class SafetyMonitorConfig(StrictConfig):
    """Limits of the safety monitor.

    Attributes:
        enabled: Whether the monitor watches the run.
        torque_share_max: Largest share of the assisted joint's effort limit its measured
            torque may take [-].
        path_speed_max_per_s: Largest ``|ẋ|`` [1/s].
        periods: Control periods in a row past a limit that stop the tracker.
    """

    enabled: bool = True
    torque_share_max: float = Field(default=0.95, gt=0.0, le=1.0)
    path_speed_max_per_s: float = Field(default=0.5, gt=0.0)
    periods: int = Field(default=4, ge=1, le=200)


class CommandedPathFollower(PathFollower, Protocol):
    """A path follower whose joint commands come from a `PathCommand` (``θ(x)``)."""

    command: PathCommand


class SafetyMonitor:
    """A `PathFollower` that runs another one and holds it when a limit is passed.

    Args:
        follower: The tracker watched.
        joint_index: The assisted joint's index in the joint vectors.
        effort_limit_Nm: Its effort limit [N·m].
        config: The limits.
    """

    def __init__(
        self,
        follower: CommandedPathFollower,
        joint_index: int,
        effort_limit_Nm: float,
        config: SafetyMonitorConfig | None = None,
    ) -> None:
        self.follower = follower
        self.joint_index = joint_index
        self.effort_limit_Nm = effort_limit_Nm
        self.config = config or SafetyMonitorConfig()
        self.held_at_s: float | None = None
        self.reason = ""
        self._held_x = 0.0
        self._past = 0
        self._started = False

    @property
    def x(self) -> float:
        """The path parameter [-] (where it was held, once held)."""
        return self._held_x if self.held_at_s is not None else self.follower.x

    @property
    def x_rate(self) -> float:
        """Its rate [1/s] (0 once held)."""
        return 0.0 if self.held_at_s is not None else self.follower.x_rate

    @property
    def assist_estimate_Nm(self) -> float:
        """The watched tracker's ``τ̂_ast`` [N·m]."""
        return self.follower.assist_estimate_Nm

    def reset(self, sensors: Sensors) -> None:
        """Reset the tracker; nothing held."""
        self.follower.reset(sensors)
        self.held_at_s = None
        self.reason = ""
        self._past = 0
        self._started = True

    def step(self, sensors: Sensors) -> JointCommand:
        """The tracker's command, or once a limit was passed, the posture where it was held."""
        if not self._started:
            raise SimulationError("SafetyMonitor.step called before reset")
        if self.held_at_s is not None:
            return self.follower.command.at(self._held_x)
        c = self.config
        torque = float(sensors.joint_torques_Nm[self.joint_index])
        speed = self.follower.x_rate
        limit = c.torque_share_max * self.effort_limit_Nm
        if abs(torque) > limit:
            why = f"assisted joint torque {abs(torque):.0f} N·m past {limit:.0f} N·m"
        elif abs(speed) > c.path_speed_max_per_s:
            why = f"path speed {abs(speed):.2f}/s past {c.path_speed_max_per_s:g}/s"
        else:
            why = ""
        self._past = self._past + 1 if why else 0
        if self._past >= c.periods:
            self.held_at_s = sensors.time_s
            self.reason = why
            self._held_x = self.follower.x
            return self.follower.command.at(self._held_x)
        return self.follower.step(sensors)
