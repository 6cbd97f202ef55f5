"""`VectorFieldTracker`: the Chapter 5 controller (observer + vector field), device-agnostic.

Each control period: the observer updates ``τ̂_ast`` from the assisted joint's torque and velocity;
the field at ``(x, τ̂_ast)`` gives ``ẋ`` (smoothed, bounded); ``x`` is integrated and clipped to
[0, 1]; the robot is commanded to ``θ(x)``. It never knows when the device is switched.
"""

from __future__ import annotations

from pydantic import Field

from exobench.control.path_command import PathCommand
from exobench.control.path_parameter import PathParameter
from exobench.errors import SimulationError
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.io.config_file import StrictConfig
from exobench.motion.vector_field import VectorField
from exobench.robot.interface import JointCommand, Sensors


class VectorFieldTrackerConfig(StrictConfig):
    """Rate shaping of the tracker.

    Attributes:
        smoothing: First-order smoothing of ``ẋ`` per control period, in [0, 1).
        max_speed_per_s: Largest ``|ẋ|`` [1/s].
    """

    smoothing: float = Field(default=0.9, ge=0, lt=1)
    max_speed_per_s: float = Field(default=0.1, gt=0)


class VectorFieldTracker:
    """Follows the lift–hold–lower sequence as the interaction with the device warrants.

    Args:
        command: Builds joint commands from ``x``.
        field: The vector field of the sequence.
        observer: The assist-torque observer of the assisted joint.
        joint_index: Index of the assisted joint in the joint vectors.
        period_s: Control period [s].
        config: Rate shaping.
        start_x: Where `reset` puts the robot on the path [-].
    """

    def __init__(
        self,
        command: PathCommand,
        field: VectorField,
        observer: AssistTorqueObserver,
        joint_index: int,
        period_s: float,
        config: VectorFieldTrackerConfig | None = None,
        start_x: float = 0.0,
    ) -> None:
        self.command = command
        self.field = field
        self.observer = observer
        self.joint_index = joint_index
        self.period_s = period_s
        self.config = config or VectorFieldTrackerConfig()
        self.start_x = start_x
        c = self.config
        self.parameter = PathParameter(period_s, c.smoothing, c.max_speed_per_s)
        self.assist_Nm = 0.0
        self._started = False

    @property
    def x(self) -> float:
        """The path parameter [-]."""
        return self.parameter.x

    @property
    def x_rate(self) -> float:
        """Its rate [1/s]."""
        return self.parameter.rate

    @property
    def assist_estimate_Nm(self) -> float:
        """The observer's ``τ̂_ast`` [N·m]."""
        return self.assist_Nm

    def reset(self, sensors: Sensors) -> None:
        """Start at ``start_x`` at rest, the observer initialized from the current readings."""
        self.parameter.reset(self.start_x)
        j = self.joint_index
        self.assist_Nm = self.observer.reset(
            self.x,
            float(sensors.joint_torques_Nm[j]),
            float(sensors.joint_velocities_rad_s[j]),
        )
        self._started = True

    def step(self, sensors: Sensors) -> JointCommand:
        """Observe, follow the field, command ``θ(x)``."""
        if not self._started:
            raise SimulationError("VectorFieldTracker.step called before reset")
        j = self.joint_index
        self.assist_Nm = self.observer.step(
            self.x,
            float(sensors.joint_torques_Nm[j]),
            float(sensors.joint_velocities_rad_s[j]),
        )
        x = self.parameter.advance(self.field.at(self.x, self.assist_Nm).x_rate)
        return self.command.at(x)
