"""A person's trial (upright → bent → upright) made into the lift–hold–lower sequence."""

import json

import numpy as np
import pytest

from exobench.cli import main
from exobench.motion.lift import lift_trajectory
from exobench.motion.recorded_motion import (
    RecordedMotionConfig,
    RecordedMotionError,
    eased_speed,
    lift_hold_lower,
    recorded_start,
)
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.dynamics import frame_placement
from exobench.robot.robot_config import wrist_loads


def _person_like(jvrc):
    robot = jvrc.with_point_masses(wrist_loads(2.0))
    built_in = lift_trajectory(robot)
    (_, _, t_lift), _, (_, t_hold, _) = built_in.phases
    times, joints = built_in.times_s, built_in.positions_rad
    lift = joints[times <= t_lift + 1e-9]
    lower = joints[times >= t_hold - 1e-9]
    positions = np.vstack([lower, lift[1:]])
    trial = JointTrajectory(np.arange(len(positions)) / 100.0, robot.joint_names, positions)
    return robot, trial, lift, lower


def person_like_trial(jvrc):
    """The built-in lift's lowering then its lift: upright, bent, upright, like a trial."""
    return _person_like(jvrc)[1]


@pytest.fixture(scope="module")
def person_like(jvrc):
    """The built-in lift's lowering then its lift: upright, bent, upright, like a trial."""
    return _person_like(jvrc)


def test_the_sequence_is_the_trials_lift_a_hold_and_its_lowering(person_like, tmp_path):
    robot, trial, lift, lower = person_like
    config = RecordedMotionConfig(trajectory=tmp_path / "unused.csv", hold_duration_s=2.0)
    sequence = lift_hold_lower(robot, trial, config)
    names = [name for name, _, _ in sequence.phases]
    assert names == ["lift", "hold", "lower"]
    (_, _, t_lift), (_, _, t_hold), (_, _, t_end) = sequence.phases
    assert t_hold - t_lift == pytest.approx(2.0, abs=0.011)
    assert t_end == pytest.approx(sequence.times_s[-1])
    got = sequence.positions_rad
    n_lift = round(t_lift * 100.0) + 1
    # The lift and the lowering are the trial's own, cut to where they move and re-timed.
    np.testing.assert_allclose(got[:n_lift], eased_speed(lift), atol=1e-12)
    np.testing.assert_allclose(got[-n_lift:], eased_speed(lower)[-n_lift:], atol=1e-12)
    # It starts bent, both soles on the floor.
    start = recorded_start(robot, sequence)
    data = robot.create_data()
    for side in robot.soles:
        assert abs(frame_placement(robot, data, start.q, f"{side}_sole").translation[2]) < 1e-3
    np.testing.assert_allclose(start.joint_positions, got[0])


def test_eased_speed_drops_the_pauses_and_eases_in_and_out():
    # One joint: still, a slow then a fast ramp, still again (a person's pause, move, pause).
    angle = np.concatenate([np.zeros(20), np.linspace(0, 0.2, 30), np.linspace(0.2, 1.0, 10)[1:]])
    samples = np.column_stack([np.concatenate([angle, np.ones(20)]), np.zeros(79)])
    eased = eased_speed(samples)
    # The moving part's samples, as many as it had: the pauses are gone.
    assert eased.shape[0] == 39
    # Along the arc (here the one joint's angle), the cosine profile: from rest, to rest.
    profile = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0.0, 1.0, 39))
    np.testing.assert_allclose(eased[:, 0], profile, atol=1e-9)


def test_a_motion_that_does_not_bend_is_refused(jvrc, tmp_path):
    standing = np.zeros((50, jvrc.n_joints))
    trial = JointTrajectory(np.arange(50) / 100.0, jvrc.joint_names, standing)
    with pytest.raises(RecordedMotionError, match="does not bend and rise again"):
        lift_hold_lower(jvrc, trial, RecordedMotionConfig(trajectory=tmp_path / "x.csv"))


@pytest.mark.slow
def test_the_device_lifts_the_robot_along_a_recorded_motion(person_like, tmp_path):
    _, trial, _, _ = person_like
    path = tmp_path / "trajectory.csv"
    trial.save(path)
    config = tmp_path / "run.yaml"
    config.write_text(f"duration_s: 12\nrender: false\nmotion:\n  trajectory: {path}\n")
    out = tmp_path / "run"
    assert main(["run", str(config), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False
    assert summary["x_max"] >= summary["lift_end_x"] - 0.01
    assert summary["observer_rms_error_pct"] <= 5.0


@pytest.mark.parametrize("max_pace", [0.5, 5.0])
def test_the_tracker_never_outpaces_the_recorded_motion(person_like, tmp_path, max_pace):
    from exobench.experiments.lift_config import LiftRunConfig
    from exobench.experiments.lift_setup import LiftSetup

    robot, trial, _, _ = person_like
    path = tmp_path / "trajectory.csv"
    trial.save(path)
    config = LiftRunConfig.model_validate(
        {"motion": {"trajectory": str(path), "max_pace": max_pace}, "render": False}
    )
    setup = LiftSetup(robot, config)
    # The sequence's own pace is its duration's inverse (x is normalized time).
    own = 1.0 / setup.path.duration_s
    cap = config.controller.tracker.max_speed_per_s
    assert setup.tracker.parameter.max_speed_per_s == pytest.approx(min(cap, max_pace * own))
