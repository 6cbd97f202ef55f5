"""The device fitted to Talos and G1 holds the bent posture, and their evaluations are right.

The shipped examples (`examples/evaluate_talos.yaml`, `examples/evaluate_g1.yaml`) run as a user
runs them; the waist's extraction is checked against the simulator's truth.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from exobench.cli import main
from exobench.evaluation.config import EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from exobench.io.config_file import load_config
from tests.robot.test_bundled_robots import _needs_provider

EXAMPLES = Path(__file__).parents[2] / "examples"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos", "g1"])
def test_the_fitted_device_holds_the_bent_posture(name, tmp_path):
    _needs_provider(name)
    out = tmp_path / "hold"
    args = ["sim", "hold", "--robot", name, "--schedule", "on=2,off=8", "--no-snapshot"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["robot"] == {"talos": "Talos", "g1": "G1"}[name]
    assert summary["fell"] is False and summary["mujoco_warnings"] == 0
    assert summary["peak_pressure_MPa"] == pytest.approx(0.3, abs=0.01)
    for joint in ("waist", "hip_right", "hip_left"):
        change = summary[f"{joint}_servo_torque_change_Nm"]
        truth = summary[f"device_{joint}_torque_truth_Nm"]
        assert abs(truth) > 3.0
        assert change == pytest.approx(-truth, rel=0.03), joint
    # The device lifts the trunk: an extension torque at the waist.
    assert summary["device_waist_torque_truth_Nm"] < -15.0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos", "g1"])
def test_the_evaluation_on_another_robot(name, tmp_path):
    _needs_provider(name)
    config = load_config(EvaluationConfig, EXAMPLES / f"evaluate_{name}.yaml")
    config = config.model_copy(update={"render": False})
    summary = run_evaluation(config, tmp_path / "e", show_progress=False)
    assert len(summary.conditions) == 2
    for condition in summary.conditions.values():
        assert condition.verdict == "ok"
        waist = (condition.metrics.assist or {})["waist"]
        assert waist.truth_rms_error_pct is not None and waist.truth_rms_error_pct <= 3.0
        assert waist.mean_Nm < -5.0
