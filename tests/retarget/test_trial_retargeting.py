"""A session's trial as a run's motion: retargeted once, cached, refused when infeasible."""

import json

import pytest

from exobench.errors import RetargetError
from exobench.experiments.lift_config import LiftRunConfig
from exobench.retarget import trial_retargeting
from exobench.retarget.retargeting import RetargetConfig
from exobench.retarget.trial_retargeting import RetargetedTrialConfig, retargeted_trial


@pytest.fixture(scope="module")
def session(stoop_5kg_session):
    return stoop_5kg_session


def test_a_trial_is_retargeted_once_then_read_from_the_cache(session, jvrc, tmp_path, monkeypatch):
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path / "cache"))
    config = RetargetConfig(frame_step=4)
    first = retargeted_trial(session, "stoop_5kg_device", jvrc, config)
    summary = json.loads(first.with_suffix(".summary.json").read_text())
    assert summary["verdict"] == "ok" and summary["source"]["device"] is True
    text = first.read_text()

    def no_second_retargeting(*args, **kwargs):
        raise AssertionError("retargeted again although cached")

    monkeypatch.setattr(trial_retargeting, "retarget_recording", no_second_retargeting)
    again = retargeted_trial(session, "stoop_5kg_device", jvrc, config)
    assert again == first and again.read_text() == text
    # Another config is another entry.
    monkeypatch.undo()
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path / "cache"))
    other = retargeted_trial(session, "stoop_5kg_device", jvrc, RetargetConfig(frame_step=5))
    assert other != first


def test_the_config_accepts_a_session_and_a_trial(session, jvrc, tmp_path, monkeypatch):
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path / "cache"))
    run = LiftRunConfig.model_validate(
        {
            "motion": {
                "session": str(session),
                "trial": "stoop_5kg_nodevice",
                "retarget": {"frame_step": 4},
            }
        }
    )
    assert isinstance(run.motion, RetargetedTrialConfig)
    recorded = run.motion.recorded(jvrc)
    assert recorded.trajectory.is_file() and recorded.hold_duration_s == run.motion.hold_duration_s


def test_a_trial_the_robot_cannot_follow_is_refused(session, jvrc, tmp_path, monkeypatch):
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path / "cache"))
    # A marker fit that the verdict cannot accept.
    config = RetargetConfig(frame_step=4, marker_rms_max_m=0.001)
    with pytest.raises(RetargetError, match=r"cannot follow trial 'stoop_5kg_device'.*markers fit"):
        retargeted_trial(session, "stoop_5kg_device", jvrc, config)
