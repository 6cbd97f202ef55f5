"""The evaluation end to end: the demo, the report in a browser, verdicts, atomicity."""

import json
from dataclasses import replace

import pytest

from exobench.cli import main
from exobench.evaluation import evaluate as evaluation
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from tests.browser import open_report
from tests.rendering import check_rendered

KEYS = ("mean_Nm", "peak_Nm", "truth_rms_error_pct", "truth_peak_error_pct")


def _short(**kwargs):
    return EvaluationConfig(
        duration_s=kwargs.pop("duration_s", 9.0),
        conditions=kwargs.pop("conditions", (ConditionConfig(name="4kg", load_kg=4.0),)),
        **kwargs,
    )


@pytest.mark.slow
def test_demo_gives_every_figure_for_both_loads(tmp_path):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for name in ("4kg", "6kg"):
        condition = summary[name]
        assert condition["verdict"] == "ok"
        for joint in ("waist", "hip_left", "hip_right", "knee_left", "knee_right"):
            for key in KEYS:
                assert key in condition["assist"][joint]
        waist = condition["assist"]["waist"]
        # Pre-settled starts and a replay that reaches step 1's angles (0.30 / 0.40 % RMS and
        # 1.1 / 1.5 % at the peak when measured; a plain replay from rest gave 1.4 / 2.1 % and
        # 7.7 / 5.9 %).
        assert waist["truth_rms_error_pct"] <= 1.0
        assert waist["truth_peak_error_pct"] <= 3.0
        # Within 0.05° of step 1 at the waist at every sample at 4 kg (measured 0.031°; 0.19°
        # before the upper body's inertial correction). At 6 kg the device-less waist would
        # need 103 N·m for 0.2 s, past its motor's 100 N·m (measured 0.047–0.074°; 0.22°).
        assert condition["replays"] == 3
        assert 1 <= condition["replay_kept"] <= 3
        assert condition["replay_max_error_deg"] <= (0.05 if name == "4kg" else 0.1)
        assert max(condition["replay_max_error_deg_by_joint"].values()) <= 0.15
        # The device lifts the trunk: a negative (extension) assist at the waist.
        assert waist["mean_Nm"] < -10.0 and waist["peak_Nm"] < -50.0
    # More load, more assist (the thesis: 30/70 N·m at 4 kg, 40/85 N·m at 6 kg).
    assert (
        summary["6kg"]["assist"]["waist"]["peak_Nm"] < summary["4kg"]["assist"]["waist"]["peak_Nm"]
    )
    assert (out / "report.html").is_file() and any((out / "pi").glob("*.yaml"))


@pytest.mark.slow
def test_report_opens_in_a_browser_with_every_figure(tmp_path):
    out = tmp_path / "evaluation"
    summary = run_evaluation(_short(), out, show_progress=False)
    strip = summary.conditions["4kg"].facts.rendered
    assert strip is not None
    check_rendered(out / "conditions" / "4kg" / "strip.png", strip.strip, strip.strip_skipped)
    assert open_report(out / "report.html", tmp_path, screenshot="report.png") >= 5


@pytest.mark.slow
def test_a_device_too_weak_to_lift_gets_a_verdict_not_numbers(tmp_path):
    weak = (ConditionConfig(name="6kg", load_kg=6.0, target_pressure_MPa=0.2),)
    summary = run_evaluation(
        _short(conditions=weak, render=False), tmp_path / "e", show_progress=False
    )
    weak_result = summary.conditions["6kg"]
    assert "did not lift" in weak_result.verdict and weak_result.metrics.assist is None
    assert weak_result.indices is None and summary.verdict != "ok"
    on_disk = json.loads((tmp_path / "e" / "summary.json").read_text())
    assert on_disk["6kg"]["assist"] is None and "per_phase" not in on_disk["6kg"]
    assert (tmp_path / "e" / "report.html").is_file()


@pytest.mark.slow
def test_same_config_same_numbers(tmp_path):
    config = _short(duration_s=6.0, render=False)
    first = run_evaluation(config, tmp_path / "a", show_progress=False)
    second = run_evaluation(config, tmp_path / "b", show_progress=False)
    for name in ("with_device.csv", "without_device.csv", "assist.csv"):
        a = (tmp_path / "a" / "conditions" / "4kg" / name).read_bytes()
        assert a == (tmp_path / "b" / "conditions" / "4kg" / name).read_bytes()
    for name, result in first.conditions.items():
        other = second.conditions[name]
        assert result.metrics == other.metrics and result.indices == other.indices
        assert replace(result.facts, wall_time_s=0.0) == replace(other.facts, wall_time_s=0.0)


@pytest.mark.slow
def test_passive_device_evaluated_with_played_motion(tmp_path):
    from exobench.devices.config import PassiveElasticConfig

    config = _short(
        device=PassiveElasticConfig(),
        step1="playback",
        conditions=(ConditionConfig(name="noload", load_kg=0.0),),
        render=False,
    )
    summary = run_evaluation(config, tmp_path / "e", show_progress=False)
    result = summary.conditions["noload"]
    assert result.verdict == "ok" and result.metrics.assist is not None
    waist = result.metrics.assist["waist"]
    assert waist.peak_Nm < -20.0
    assert waist.truth_rms_error_pct is not None and waist.truth_rms_error_pct <= 5.0


def test_an_interrupted_evaluation_leaves_nothing(tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(evaluation, "run_condition", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_evaluation(_short(), tmp_path / "e", show_progress=False)
    assert list(tmp_path.iterdir()) == []


def test_report_of_a_folder_that_is_not_an_evaluation(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "not an evaluation run directory" in capsys.readouterr().err
