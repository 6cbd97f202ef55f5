"""`with_inertial_errors`: the robot as a controller with an imperfect model believes it to be.

No robot's inertial parameters are known exactly: CAD masses miss cables, paint and motors'
spread, and centres of mass are off by millimetres to centimetres. A controller built on such a
model computes its reference torques and its observer's inertia from the wrong numbers, while
the robot moves by its own. This model error is drawn per body from a seed: each body's mass
scaled by ``1 + ε`` (its rotational inertia with it), ``ε ~ N(0, σ_m)`` clipped to ±3 σ_m, and its
centre of mass moved by ``δ ~ N(0, σ_c)`` per axis.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
from pydantic import Field

from exobench.io.config_file import MAX_SEED, StrictConfig
from exobench.robot.model import RobotModel


class InertialErrorConfig(StrictConfig):
    """How far the controller's model is off the robot's inertial parameters.

    Attributes:
        mass_rel: Standard deviation of each body's relative mass error [-] (0.1: 10 %).
        com_m: Standard deviation of each body's centre-of-mass error, per axis [m].
        seed: Seed of the draw; the same seed, the same wrong model.
    """

    mass_rel: float = Field(default=0.0, ge=0.0, le=0.3)
    com_m: float = Field(default=0.0, ge=0.0, le=0.05)
    seed: int = Field(default=0, ge=0, le=MAX_SEED)

    @property
    def enabled(self) -> bool:
        """Whether the model is off at all."""
        return self.mass_rel > 0.0 or self.com_m > 0.0


def with_inertial_errors(robot: RobotModel, config: InertialErrorConfig) -> RobotModel:
    """A copy of ``robot`` whose bodies' masses and centres of mass are off by a seeded draw.

    Args:
        robot: The robot's true model (before point masses are added, so that the loads the
            controller is told of stay exact).
        config: The errors' spread and seed.

    Returns:
        The believed model (``robot`` itself when the errors are off).
    """
    if not config.enabled:
        return robot
    rng = np.random.default_rng(config.seed)
    model = pin.Model(robot.pinocchio)
    for i in range(1, model.njoints):
        inertia = model.inertias[i]
        if inertia.mass <= 0.0:
            continue
        sigma = config.mass_rel
        scale = (
            1.0 + float(np.clip(rng.normal(0.0, sigma), -3 * sigma, 3 * sigma)) if sigma else 1.0
        )
        shift = rng.normal(0.0, config.com_m, size=3) if config.com_m > 0.0 else np.zeros(3)
        model.inertias[i] = pin.Inertia(
            inertia.mass * scale, inertia.lever + shift, inertia.inertia * scale
        )
    return replace(robot, pinocchio=model)
