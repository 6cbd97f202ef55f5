"""The legs' loops closed again: the free sole back on its placement, the rest untouched."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exobench.retarget.feasibility import planted_sole_targets, rate_limit_joint_angles
from exobench.retarget.sole_closure import replant_soles
from exobench.robot.dynamics import frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.standing_posture import solve_standing_posture


def _planted(jvrc):
    standing = solve_standing_posture(jvrc).joint_positions
    q = jvrc.configuration(standing)
    soles = planted_sole_targets(jvrc, q)
    return configuration_with_foot_fixed(jvrc, standing, "right_sole", soles["right"]), soles


def test_a_drifted_sole_is_put_back_by_its_own_leg(jvrc):
    q, soles = _planted(jvrc)
    data = jvrc.create_data()
    # The left leg's filtered angles a little off: its sole 2-4 mm away along the floor.
    rng = np.random.default_rng(2)
    left = [jvrc.joint_index(n) for n in jvrc.description.joint_groups["left_leg"]]
    drifted = q.copy()
    drifted[7 + np.array(left)] += rng.normal(0.0, 0.005, len(left))
    before = frame_placement(jvrc, data, drifted, "left_sole")
    assert np.linalg.norm((before.translation - soles["left"].translation)[:2]) > 1e-3
    fixed = replant_soles(jvrc, drifted, soles, "right")
    after = frame_placement(jvrc, data, fixed, "left_sole")
    assert np.linalg.norm(pin.log6(after.actInv(soles["left"])).vector) < 1e-6
    # Only the left leg moved; the base and the anchor's leg kept their values.
    moved = np.flatnonzero(np.abs(fixed[7:] - drifted[7:]) > 0.0)
    assert set(moved) <= set(left)
    np.testing.assert_array_equal(fixed[:7], drifted[:7])
    anchor = frame_placement(jvrc, data, fixed, "right_sole")
    assert np.linalg.norm(pin.log6(anchor.actInv(soles["right"])).vector) < 1e-9


def test_a_closed_loop_is_left_as_it_is(jvrc):
    q, _ = _planted(jvrc)
    data = jvrc.create_data()
    where = {side: frame_placement(jvrc, data, q, f"{side}_sole") for side in ("right", "left")}
    fixed = replant_soles(jvrc, q, where, "right")
    np.testing.assert_allclose(fixed, q, atol=1e-9)


def test_the_rate_limit_follows_within_the_velocity_limits():
    q = np.zeros((6, 9))
    q[:, 7] = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0]  # a jump of 1 rad in one frame
    q[:, 8] = np.linspace(0.0, 0.05, 6)  # slow: unchanged
    out = rate_limit_joint_angles(q, rate_hz=100.0, velocity_limit=np.array([30.0, 30.0]))
    np.testing.assert_allclose(out[:, 7], [0.0, 0.0, 0.3, 0.6, 0.9, 1.0])
    np.testing.assert_array_equal(out[:, 8], q[:, 8])
    assert np.all(np.abs(np.diff(out[:, 7:], axis=0)) * 100.0 <= 30.0 + 1e-9)
    np.testing.assert_array_equal(out[:, :7], q[:, :7])
    assert pytest.approx(out[-1, 7]) == 1.0
