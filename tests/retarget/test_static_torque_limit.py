"""The static-torque inequality: its rows, its Jacobian against finite differences, its effect."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.retarget.robot_loads import WornDeviceMass, with_load_and_device
from exobench.retarget.static_torque_limit import StaticTorqueLimit, contact_free_joints


@pytest.fixture(scope="module")
def loaded(jvrc):
    return with_load_and_device(jvrc, 4.0, WornDeviceMass())


def test_contact_free_joints_are_those_above_the_pelvis(loaded):
    free = contact_free_joints(loaded)
    assert {"WAIST_P", "NECK_P", "R_SHOULDER_P", "L_WRIST_Y"} <= set(free)
    assert not {"R_HIP_P", "L_KNEE", "R_ANKLE_P"} & set(free)


def test_its_rows_are_the_gravity_torques_and_their_derivative(loaded):
    import pink

    model = loaded.pinocchio
    limit = StaticTorqueLimit(loaded, 0.85)
    rng = np.random.default_rng(3)
    lower = np.maximum(model.lowerPositionLimit[7:], -1.0)
    upper = np.minimum(model.upperPositionLimit[7:], 1.0)
    for _ in range(3):
        # Seeded: a random posture and a random base orientation (gravity enters through it).
        quaternion = rng.normal(size=4)
        quaternion /= np.linalg.norm(quaternion)
        q = loaded.configuration(rng.uniform(lower, upper), np.zeros(3), quaternion)
        configuration = pink.Configuration(model, loaded.create_data(), q)
        g, h = limit.compute_qp_inequalities(configuration, 0.01)
        n = len(limit.rows)
        torque = pin.computeGeneralizedGravity(model, loaded.create_data(), q)[limit.rows]
        np.testing.assert_allclose(h[:n], limit.gain * (limit.bound_Nm - torque))
        np.testing.assert_allclose(h[n:], limit.gain * (limit.bound_Nm + torque))
        eps = 1e-6
        numeric = np.zeros((n, model.nv))
        for k in range(model.nv):
            step = np.zeros(model.nv)
            step[k] = eps
            moved = pin.integrate(model, q, step)
            after = pin.computeGeneralizedGravity(model, loaded.create_data(), moved)[limit.rows]
            numeric[:, k] = (after - torque) / eps
        np.testing.assert_allclose(g[:n], numeric, atol=1e-3 * max(1.0, np.abs(numeric).max()))
        np.testing.assert_allclose(g[n:], -g[:n])


def test_a_step_that_the_limit_allows_keeps_the_waist_within_its_share(loaded):
    import pink
    import qpsolvers

    model = loaded.pinocchio
    limit = StaticTorqueLimit(loaded, 0.5)
    waist = limit.joints.index("WAIST_P")
    joints = np.zeros(loaded.n_joints)
    joints[loaded.joint_index("WAIST_P")] = 0.3
    q = loaded.configuration(joints)
    configuration = pink.Configuration(model, loaded.create_data(), q)
    g, h = limit.compute_qp_inequalities(configuration, 0.01)
    # Ask for a deep waist bend; the QP gives the nearest step that the limit allows.
    wanted = np.zeros(model.nv)
    wanted[6 + loaded.joint_index("WAIST_P")] = 1.2
    step = qpsolvers.solve_qp(np.eye(model.nv), -wanted, g, h, solver="daqp")
    moved = pin.integrate(model, q, step)
    after = pin.computeGeneralizedGravity(model, loaded.create_data(), moved)
    bound = limit.bound_Nm[waist]
    before = abs(pin.computeGeneralizedGravity(model, loaded.create_data(), q)[limit.rows[waist]])
    assert before < bound
    # First order, half the room per step: within the bound up to the linearization's error.
    assert abs(after[limit.rows[waist]]) <= bound + 0.05 * bound
    # The limit engaged: the waist moved, but less than asked.
    assert 0.0 < step[6 + loaded.joint_index("WAIST_P")] < 1.2
