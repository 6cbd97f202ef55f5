"""The chain in one command: the synthetic person's lift analysed, retargeted, evaluated."""

import json

import numpy as np
import pytest

from exobench.cli import main
from exobench.evaluation.person_to_robot_report import person_time_of_path
from exobench.motion.recorded_motion import RecordedMotionConfig, lift_hold_lower_frames
from tests.motion.test_recorded_motion import person_like_trial


def test_the_path_maps_back_onto_the_persons_time(jvrc, tmp_path):
    trial = person_like_trial(jvrc)
    config = RecordedMotionConfig(trajectory=tmp_path / "unused.csv", hold_duration_s=2.0)
    sequence, frames = lift_hold_lower_frames(jvrc, trial, config)
    (_, _, t_lift), (_, _, t_hold), _ = sequence.phases
    end = sequence.times_s[-1]
    x = np.array([0.0, t_lift / end, 0.5 * (t_lift + t_hold) / end, 1.0])
    seconds = person_time_of_path(trial, config, x, time_scale=2.0)
    # The start is where the trial starts to rise from its deepest sample, the lift's end its
    # last moving sample, the hold has no time on the trial, and the lowering ends where the
    # trial stopped going down (before the pause at the bottom).
    rate = 100.0
    assert seconds[0] == pytest.approx(frames[0] / rate / 2.0)
    assert seconds[1] == pytest.approx(frames[round(t_lift * rate)] / rate / 2.0)
    assert np.isnan(seconds[2])
    assert seconds[3] == pytest.approx(frames[-1] / rate / 2.0)
    assert seconds[3] < seconds[0] < seconds[1]


@pytest.mark.slow
def test_the_chain_from_the_person_to_the_robots_assist(tmp_path):
    out = tmp_path / "chain"
    assert main(["chain", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "ok"
    human, robot = summary["human"], summary["robot"]
    # The person leaves most of the lumbar moment to the device; the robot, given the
    # person's own share, is lifted by its device and the subtraction finds it.
    assert 0.5 < human["device_share_mean"] < 0.9
    assert summary["retarget"]["verdict"] == "ok"
    assert robot["verdict"] == "ok" and robot["waist_assist_peak_Nm"] < -80.0
    # Measured 2.38 % RMS and 2.13 % at the peak (1.41 % and 1.10 % before the identification
    # halved its overshooting steps; the tracker at most 0.6 times the sequence's own pace, 28 s
    # steps; docs/retarget.md): within the 3 % RMS.
    assert robot["waist_truth_rms_error_pct"] <= 3.0
    assert robot["waist_truth_peak_error_pct"] <= 3.0
    for name in (
        "person/session.yaml",
        "human/summary.json",
        "retarget/trajectory.csv",
        "robot/report.html",
        "robot_own_share.csv",
        "person_and_robot.png",
    ):
        assert (out / name).is_file(), name
    # The robot's config names the files where they are, so it runs again.
    config = (out / "robot" / "config.yaml").read_text()
    assert str(out.resolve() / "retarget" / "trajectory.csv") in config
    assert ".partial-" not in config
