"""`solve_ik_boxed` against Pink's `solve_ik`: the same QP, the joints' limits as bounds."""

import numpy as np
import pink
import pytest
from pink.limits import ConfigurationLimit, VelocityLimit
from pink.tasks import FrameTask, PostureTask

from exobench.retarget.boxed_ik import joint_limit_bounds, solve_ik_boxed
from exobench.robot.standing_posture import solve_standing_posture


def _problem(jvrc, seed):
    model = jvrc.pinocchio
    rng = np.random.default_rng(seed)
    q = solve_standing_posture(jvrc).q.copy()
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    # Some joints on or next to a limit, so that bounds are active.
    q[7:] = np.clip(q[7:] + rng.normal(0.0, 0.6, model.nq - 7), lower, upper)
    configuration = pink.Configuration(model, model.createData(), q)
    posture = PostureTask(cost=1.0)
    target = q.copy()
    target[7:] = rng.uniform(lower, upper)
    posture.set_target(target)
    foot = FrameTask("right_sole", position_cost=100.0, orientation_cost=100.0)
    foot.set_target(configuration.get_transform_frame_to_world("right_sole"))
    return configuration, [foot, posture]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_boxed_qp_has_pinks_solution(jvrc, seed):
    configuration, tasks = _problem(jvrc, seed)
    model = jvrc.pinocchio
    limits = [ConfigurationLimit(model), VelocityLimit(model)]
    dt = 0.005
    expected = pink.solve_ik(configuration, tasks, dt, solver="daqp", limits=limits)
    boxed = solve_ik_boxed(configuration, tasks, dt, limits)
    np.testing.assert_allclose(boxed, expected, atol=1e-7)
    # And the limits bind: some joint is stopped by its position or its velocity bound.
    lower, upper = joint_limit_bounds(configuration, dt, limits)
    step = boxed * dt
    assert np.all(step >= lower - 1e-9) and np.all(step <= upper + 1e-9)
    assert np.any(np.isclose(step, lower, atol=1e-9) | np.isclose(step, upper, atol=1e-9))


def test_bounds_are_pinks_rows(jvrc):
    configuration, _ = _problem(jvrc, 4)
    model, dt = jvrc.pinocchio, 0.01
    for limit in (ConfigurationLimit(model), VelocityLimit(model)):
        lower, upper = joint_limit_bounds(configuration, dt, [limit])
        g, h = limit.compute_qp_inequalities(configuration, dt)
        # Pink's rows G Δq ≤ h are [P; −P] Δq ≤ [most; −least].
        count = len(limit.indices)
        np.testing.assert_allclose(upper[limit.indices], h[:count])
        np.testing.assert_allclose(lower[limit.indices], -h[count:])
        np.testing.assert_array_equal(g[:count], limit.projection_matrix)
        free = np.setdiff1d(np.arange(model.nv), limit.indices)
        assert np.all(upper[free] >= 1e29) and np.all(lower[free] <= -1e29)
