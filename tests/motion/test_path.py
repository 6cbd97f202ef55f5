import numpy as np
import pytest

from exobench.errors import UnknownJointError
from exobench.motion.path import JointPath
from exobench.motion.trajectory import JointTrajectory, TrajectoryError


def _lift_hold_lower():
    # Waist from 0.9 rad (bent) to 0 (upright), held, then back: the same postures twice.
    t = np.linspace(0.0, 12.0, 1201)
    waist = np.where(t < 4, 0.9 * (1 + np.cos(np.pi * t / 4)) / 2, 0.0)
    waist = np.where(t > 8, 0.9 * (1 - np.cos(np.pi * (t - 8) / 4)) / 2, waist)
    knee = 0.5 + 0.5 * waist / 0.9
    phases = (("lift", 0.0, 4.0), ("hold", 4.0, 8.0), ("lower", 8.0, 12.0))
    return JointTrajectory(t, ("WAIST_P", "R_KNEE"), np.column_stack([waist, knee]), phases)


def test_path_interpolates_the_samples_and_normalizes_time():
    trajectory = _lift_hold_lower()
    path = JointPath(trajectory)
    np.testing.assert_allclose(path.position(path.x_samples), trajectory.positions_rad, atol=1e-12)
    np.testing.assert_allclose(path.position(0.0), [0.9, 1.0], atol=1e-12)
    np.testing.assert_allclose(path.position(1.0), [0.9, 1.0], atol=1e-12)
    np.testing.assert_allclose(path.position(-0.5), path.position(0.0))  # clipped
    assert path.phase_at(0.5) == "hold" and path.phase_at(0.1) == "lift"
    assert path.phases[2] == ("lower", pytest.approx(2 / 3), pytest.approx(1.0))


def test_derivatives_match_finite_differences_and_are_continuous():
    path = JointPath(_lift_hold_lower())
    h = 1e-6
    for x in (0.05, 0.2, 0.33, 0.5, 0.71, 0.95):
        numeric = (path.position(x + h) - path.position(x - h)) / (2 * h)
        np.testing.assert_allclose(path.velocity(x), numeric, atol=1e-6)
        numeric2 = (path.velocity(x + h) - path.velocity(x - h)) / (2 * h)
        np.testing.assert_allclose(path.acceleration(x), numeric2, rtol=1e-5, atol=1e-3)
    # C²: first and second derivatives agree on both sides of every knot.
    knots = path.x_samples[1:-1]
    eps = 1e-9
    for derivative in (path.velocity, path.acceleration):
        np.testing.assert_allclose(derivative(knots - eps), derivative(knots + eps), atol=1e-4)
    # The sampled motion's speed: dθ/dt = θ'(x) / duration, here the analytic cosine ramp.
    t = 2.0
    expected = -0.9 * np.pi / 8 * np.sin(np.pi * t / 4)
    assert path.velocity(t / 12.0)[0] / path.duration_s == pytest.approx(expected, rel=1e-4)


def test_trajectory_round_trip_and_errors(tmp_path):
    trajectory = _lift_hold_lower()
    trajectory.save(tmp_path / "lift.csv")
    back = JointTrajectory.load(tmp_path / "lift.csv")
    assert back.joint_names == trajectory.joint_names
    np.testing.assert_allclose(back.positions_rad, trajectory.positions_rad, rtol=1e-8)
    with pytest.raises(UnknownJointError, match="WAIST_P"):
        JointPath(trajectory, joints=("WAIST_Q",))
    with pytest.raises(TrajectoryError, match="increase"):
        JointTrajectory(np.array([0.0, 0.0]), ("A",), np.zeros((2, 1)))
    (tmp_path / "bad.csv").write_text("t,x\n0,1\n")
    with pytest.raises(TrajectoryError, match="columns"):
        JointTrajectory.load(tmp_path / "bad.csv")
    with pytest.raises(TrajectoryError, match="does not exist"):
        JointTrajectory.load(tmp_path / "missing.csv")
