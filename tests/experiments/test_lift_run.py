"""The default scenario and its variants, end to end (Chapter 4 and 5 behaviour)."""

import json

import pytest

from exobench.cli import main
from exobench.experiments.lift_config import LiftRunConfig, TorqueTrackingControllerConfig
from exobench.experiments.lift_run import run_lift
from tests.rendering import check_snapshot


@pytest.mark.slow
def test_vector_field_reproduces_lift_hold_lower_with_the_device(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "examples/lift_vector_field.yaml", "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["fell"] is False and s["mujoco_warnings"] == 0
    assert s["x_final"] == pytest.approx(1.0) and s["x_max"] == pytest.approx(1.0)
    assert s["waist_torque_max_during_lift_Nm"] <= 0.10 * s["waist_torque_peak_without_device_Nm"]
    assert s["tracking_rms_deg"] <= 1.0
    assert s["observer_rms_error_pct"] <= 5.0
    assert s["x_max_reversal"] <= 0.01
    # It rose only after the switch-on at 2 s and lowered only after the switch-off at 12 s.
    assert s["lift_start_s"] > 2.0
    for name in ("run.png", "xtau.png", "controller.csv", "device_truth.csv", "motion.csv"):
        assert (out / name).is_file()
    check_snapshot(out / "strip.png", s)


@pytest.mark.slow
def test_torque_tracking_lifts_to_the_top(tmp_path):
    config = LiftRunConfig(
        duration_s=11.0, controller=TorqueTrackingControllerConfig(), render=False
    )
    s = run_lift(config, tmp_path / "run", show_progress=False)
    assert s.fall.fell is False
    assert s.x_max == pytest.approx(1.0)
    assert s.waist_torque_max_during_lift_Nm is not None and s.tracking_rms_deg is not None
    assert s.waist_torque_max_during_lift_Nm <= 0.10 * s.waist_torque_peak_without_device_Nm
    assert s.tracking_rms_deg <= 1.0


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["vector-field", "torque-tracking"])
def test_without_a_device_the_robot_keeps_the_start_posture(tmp_path, controller):
    config = tmp_path / "none.yaml"
    config.write_text(
        f"duration_s: 20\ndevice: null\nrender: false\ncontroller: {{type: {controller}}}\n"
    )
    out = tmp_path / "run"
    assert main(["run", str(config), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["fell"] is False and s["x_max"] <= 0.02


def test_bad_run_config_is_one_line_and_writes_nothing(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text("controller: {type: telepathy}\n")
    assert main(["run", str(config), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "'vector-field', 'torque-tracking'" in err and err.count("\n") == 1
    assert not (tmp_path / "r").exists()
    assert main(["run", str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "r")]) == 2
