"""`solve_ik_boxed`: Pink's differential IK with the joints' limits given to the QP as bounds.

Pink writes its configuration and velocity limits as general inequalities ``G Δq ≤ h``: two
rows per joint and limit, four per joint with both, most of the QP's rows. They are bounds on
``Δq`` one joint at a time, ``max(g (q_min ⊖ q), −v_max dt) ≤ Δq ≤ min(g (q_max ⊖ q),
v_max dt)`` (``g``: Pink's configuration-limit gain), which DAQP treats as simple bounds, far
cheaper than rows; the QP and its solution are the same.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pink.configuration import Configuration
from pink.limits import ConfigurationLimit, Limit, VelocityLimit
from pink.tasks import Task

FloatArray = NDArray[np.float64]

UNBOUNDED = 1e30
"""What DAQP reads as no bound."""


def joint_limit_bounds(
    configuration: Configuration,
    dt: float,
    limits: Sequence[ConfigurationLimit | VelocityLimit],
) -> tuple[FloatArray, FloatArray]:
    """The displacement bounds ``lb ≤ Δq ≤ ub`` that Pink's joint limits amount to.

    Args:
        configuration: The robot's configuration.
        dt: Integration step [s].
        limits: Pink's configuration and velocity limits.

    Returns:
        ``lb``, ``ub`` (nv,), ``±UNBOUNDED`` where no limit holds [rad, m].
    """
    model, q = configuration.model, configuration.q
    lower, upper = np.full(model.nv, -UNBOUNDED), np.full(model.nv, UNBOUNDED)
    for limit in limits:
        if limit.projection_matrix is None:
            continue
        index = limit.indices
        if isinstance(limit, ConfigurationLimit):
            gain = limit.config_limit_gain
            most = gain * pin.difference(model, q, model.upperPositionLimit)[index]
            least = gain * pin.difference(model, q, model.lowerPositionLimit)[index]
        else:
            most = dt * limit.velocity_limit[index]
            least = -most
        upper[index] = np.minimum(upper[index], most)
        lower[index] = np.maximum(lower[index], least)
    return lower, upper


def solve_ik_boxed(
    configuration: Configuration,
    tasks: Sequence[Task],
    dt: float,
    joint_limits: Sequence[ConfigurationLimit | VelocityLimit],
    limits: Sequence[Limit] = (),
    barriers: Sequence[Any] = (),
) -> FloatArray:
    """`pink.solve_ik` with DAQP, the joints' limits as bounds and the others as rows.

    Args:
        configuration: The robot's configuration.
        tasks: Pink's tasks.
        dt: Integration step [s].
        joint_limits: Pink's configuration and velocity limits (bounds).
        limits: Other limits (rows).
        barriers: Pink's barriers.

    Returns:
        The velocity ``Δq / dt`` in the tangent space.

    Raises:
        pink.exceptions.NoSolutionFound: If the QP has no solution.
        pink.exceptions.NotWithinConfigurationLimits: If ``configuration`` is outside its
            limits (as `pink.solve_ik` checks).
    """
    import pink
    import qpsolvers
    from pink.exceptions import NoSolutionFound

    configuration.check_limits()
    problem = pink.build_ik(configuration, tasks, dt, limits=list(limits), barriers=barriers)
    problem.lb, problem.ub = joint_limit_bounds(configuration, dt, joint_limits)
    result = qpsolvers.solve_problem(problem, solver="daqp")
    if not result.found or result.x is None:
        raise NoSolutionFound(problem, result)
    return np.asarray(result.x / dt)
