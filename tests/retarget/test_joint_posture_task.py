"""`JointPostureTask`'s objective against Pink's `PostureTask` on random targets."""

import numpy as np
import pink
import pytest
from pink.tasks import PostureTask

from exobench.retarget.joint_posture_task import JointPostureTask
from exobench.robot.standing_posture import solve_standing_posture


@pytest.mark.parametrize(("cost", "lm_damping", "gain"), [(1.0, 0.0, 1.0), (2.5, 1e-3, 0.7)])
def test_the_objective_is_pinks(jvrc, cost, lm_damping, gain):
    model = jvrc.pinocchio
    q = solve_standing_posture(jvrc).q
    configuration = pink.Configuration(model, model.createData(), q)
    rng = np.random.default_rng(7)
    for _ in range(3):
        target = q.copy()
        target[7:] += rng.normal(0.0, 0.3, model.nq - 7)
        ours = JointPostureTask(cost=cost, lm_damping=lm_damping, gain=gain)
        pinks = PostureTask(cost=cost, lm_damping=lm_damping, gain=gain)
        ours.set_target(target)
        pinks.set_target(target)
        for mine, reference in zip(
            ours.compute_qp_objective(configuration),
            pinks.compute_qp_objective(configuration),
            strict=True,
        ):
            np.testing.assert_allclose(mine, reference, rtol=1e-12, atol=1e-15)
