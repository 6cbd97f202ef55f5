"""The compiled servo law gives the same doubles as the NumPy expression it replaced."""

import numpy as np

from exobench.sim.joint_servo import servo_torques


def test_compiled_servo_law_is_the_numpy_expression_to_the_last_bit():
    rng = np.random.default_rng(0)
    n = 44
    kp, kd = rng.uniform(100, 3000, n), rng.uniform(1, 30, n)
    limit = rng.uniform(20, 200, n)
    qpos_index, dof_index = rng.permutation(60)[:n], rng.permutation(58)[:n]
    for _ in range(50):
        previous, target = rng.normal(size=n), rng.normal(size=n)
        velocity = (target - previous) / 0.005
        qpos, qvel = rng.normal(size=60), rng.normal(scale=3, size=58)
        fraction = float(rng.uniform(0, 1))
        reference = previous + fraction * (target - previous)
        expected = kp * (reference - qpos[qpos_index])
        expected += kd * (velocity - qvel[dof_index])
        expected = np.clip(expected, -limit, limit)
        out = np.full(70, np.nan)
        where = rng.permutation(70)[:n]
        servo_torques(
            previous,
            target,
            velocity,
            fraction,
            kp,
            kd,
            limit,
            qpos,
            qvel,
            qpos_index,
            dof_index,
            out,
            where,
        )
        np.testing.assert_array_equal(out[where], expected)
        assert np.isnan(np.delete(out, where)).all()
        assert (np.abs(expected) == limit).any()  # some saturate
