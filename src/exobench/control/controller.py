"""The `Controller` protocol: what the control loop asks of every controller.

A controller is a plain object: configured by its constructor, then ``reset(sensors)`` once with
the first reading and ``step(sensors)`` once per control period. It never touches the simulator;
what it knows comes through `exobench.robot.interface`, so the same object runs on hardware.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from exobench.robot.interface import JointCommand, Sensors


@runtime_checkable
class Controller(Protocol):
    """Anything with ``reset(sensors)`` and ``step(sensors) -> command``."""

    def reset(self, sensors: Sensors) -> None:
        """Start from the first reading (before the first `step`, with the same reading)."""
        ...

    def step(self, sensors: Sensors) -> JointCommand:
        """The command for this control period."""
        ...


@runtime_checkable
class PathFollower(Controller, Protocol):
    """A controller that moves along a path ``θ(x)`` and estimates the assist torque.

    What the recorders log beside the sensors (``x``, ``ẋ``, ``τ̂_ast``).
    """

    @property
    def x(self) -> float:
        """The path parameter [-]."""
        ...

    @property
    def x_rate(self) -> float:
        """Its rate [1/s]."""
        ...

    @property
    def assist_estimate_Nm(self) -> float:
        """The observer's ``τ̂_ast`` at the assisted joint [N·m] (NaN without an observer)."""
        ...


@runtime_checkable
class OpenLoopController(Controller, Protocol):
    """A controller whose command depends on the reading's time alone (a playback).

    Its commands for a whole run are known once it is reset, so the loop may hand them to the
    robot at once (`MujocoPlant.play`); ``step`` gives the same command as
    ``commands_at([sensors.time_s])[0]``.
    """

    def commands_at(self, times_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """The joint position commands at each of ``times_s``, one row each [rad]."""
        ...
