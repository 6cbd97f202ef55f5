"""`TorqueTrackingController`: torque-feedback path tracking (METHOD.md Chapter 4, Eq. 4.12).

The law, discretized, with its signs and why:

    δx = SR(a) (τ_j − τ_ref),    SR(a) = a / (a² + k),    a = ∂f/∂x (floored, see below)
    ẋ[t] = K₁ ẋ[t−1] + (1 − K₁) G δx,    x[t+1] = clip(x[t] + ẋ[t] Δt, 0, 1)

``τ_j`` is the assisted joint's measured motor torque. A relaxed body wearing the device feels
the net torque ``τ_ast − f(x) = −τ_j`` (statics, METHOD.md's signs); ``δx`` is the step along the
path that this push makes under the local linear model ``f(x + δx) ≈ f(x) + a δx`` — so the
robot moves the way the device pushes its body, and stays where ``τ_j ≈ τ_ref``. Without a device
``τ_j = f(x)``, which on a lift from a bend pushes towards the bend: at ``x = 0`` the robot stays.
(The thesis writes ``−K₂ SR(∂f/∂x) τ_joint``; with its torques signed as METHOD.md's, that sign
would lift the robot without a device, so it is flipped.) ``G`` [1/s] is the rate at which the
step is taken, ``K₁`` a first-order smoothing, ``k`` [(N·m)²] the singularity-robust damping.

End-of-path stall (the thesis's robot held 20 N·m after stopping): a path that starts and ends at
rest has ``∂f/∂x → 0`` at its ends, so ``SR(a) → 0`` and the update stops while torque is still
there. The slope is floored, ``|a| ≥ a_min``, with the sign of the path's overall trend
``f(1) − f(0)``, so the law keeps acting to the ends; ``x`` then stops only at a path end or where
the torque is at its reference.
"""

from __future__ import annotations

import math

from pydantic import Field

from exobench.control.path_command import PathCommand
from exobench.control.path_parameter import PathParameter
from exobench.errors import SimulationError
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.io.config_file import StrictConfig
from exobench.motion.path_table import PathTable
from exobench.robot.interface import JointCommand, Sensors


class TorqueTrackingConfig(StrictConfig):
    """Gains of the torque-feedback tracker.

    Attributes:
        rate_per_s: ``G``: rate at which the torque-balancing step is taken [1/s].
        smoothing: ``K₁`` in [0, 1).
        sr_damping_Nm2: ``k`` of the singularity-robust inverse [(N·m)²].
        slope_floor_Nm: ``a_min``: least ``|∂f/∂x|`` used [N·m].
        torque_ref_Nm: ``τ_ref`` [N·m].
        max_speed_per_s: Largest ``|ẋ|`` [1/s].
    """

    rate_per_s: float = Field(default=4.0, gt=0)
    smoothing: float = Field(default=0.9, ge=0, lt=1)
    sr_damping_Nm2: float = Field(default=25.0, gt=0)
    slope_floor_Nm: float = Field(default=40.0, gt=0)
    torque_ref_Nm: float = 0.0
    max_speed_per_s: float = Field(default=0.5, gt=0)


class TorqueTrackingController:
    """Moves along ``θ(x)`` so that the assisted joint's torque goes to ``τ_ref``.

    Args:
        command: Builds joint commands from ``x``.
        reference: ``f(x)`` of the assisted joint.
        joint_index: Index of the assisted joint in the joint vectors.
        period_s: Control period [s].
        config: Gains.
        observer: An assist-torque observer it steps alongside, for the record only (the law
            does not use it); None for none.
        start_x: Where `reset` puts the robot on the path [-].
    """

    def __init__(
        self,
        command: PathCommand,
        reference: PathTable,
        joint_index: int,
        period_s: float,
        config: TorqueTrackingConfig | None = None,
        observer: AssistTorqueObserver | None = None,
        start_x: float = 0.0,
    ) -> None:
        self.command = command
        self.reference = reference
        self.joint_index = joint_index
        self.period_s = period_s
        self.config = config or TorqueTrackingConfig()
        self.observer = observer
        self.start_x = start_x
        trend = float(reference.values[-1, 0] - reference.values[0, 0])
        self._trend_sign = 1.0 if trend >= 0 else -1.0
        c = self.config
        self.parameter = PathParameter(period_s, c.smoothing, c.max_speed_per_s)
        self._started = False

    @property
    def x(self) -> float:
        """The path parameter [-]."""
        return self.parameter.x

    @x.setter
    def x(self, value: float) -> None:
        self.parameter.x = value

    @property
    def x_rate(self) -> float:
        """Its rate [1/s]."""
        return self.parameter.rate

    @property
    def assist_estimate_Nm(self) -> float:
        """The observer's ``τ̂_ast`` [N·m] (NaN without an observer)."""
        return self.observer.estimate_Nm if self.observer is not None else math.nan

    def reset(self, sensors: Sensors) -> None:
        """Start at ``start_x`` at rest, the observer initialized from the current readings."""
        self.parameter.reset(self.start_x)
        if self.observer is not None:
            j = self.joint_index
            self.observer.reset(
                self.x, float(sensors.joint_torques_Nm[j]), float(sensors.joint_velocities_rad_s[j])
            )
        self._started = True

    def path_step(self, torque_Nm: float) -> float:
        """``δx`` for a measured torque at the current ``x`` (the law's core)."""
        c = self.config
        slope = self.reference.scalar(self.x)[1]
        if abs(slope) < c.slope_floor_Nm:
            slope = math.copysign(c.slope_floor_Nm, slope if slope != 0 else self._trend_sign)
            if slope * self._trend_sign < 0:
                slope = self._trend_sign * c.slope_floor_Nm
        return slope / (slope * slope + c.sr_damping_Nm2) * (torque_Nm - c.torque_ref_Nm)

    def step(self, sensors: Sensors) -> JointCommand:
        """Update ``x`` from the joint torque and command ``θ(x)``."""
        if not self._started:
            raise SimulationError("TorqueTrackingController.step called before reset")
        torque = float(sensors.joint_torques_Nm[self.joint_index])
        x = self.parameter.advance(self.config.rate_per_s * self.path_step(torque))
        if self.observer is not None:
            velocity = float(sensors.joint_velocities_rad_s[self.joint_index])
            self.observer.step(x, torque, velocity)
        return self.command.at(x)
