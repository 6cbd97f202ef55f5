import json

import pytest

from exobench.cli import main
from exobench.devices.config import IdealTorqueConfig, TorquePoint
from exobench.devices.schedule import parse_schedule
from exobench.experiments.hold import run_hold
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.settle_windows import settle_windows
from tests.rendering import check_snapshot


def test_settle_windows():
    assert settle_windows(parse_schedule("on=2,off=8"), 14.0) == ((7.0, 8.0), (13.0, 14.0))
    assert settle_windows(parse_schedule("on=5"), 12.0) == ((11.0, 12.0), (4.0, 5.0))
    assert settle_windows(parse_schedule("on=2"), 3.0) == (None, None)
    assert settle_windows(None, 10.0) == (None, None)


@pytest.mark.slow
def test_pneumatic_device_static_check_at_waist_and_hips(tmp_path):
    out = tmp_path / "hold"
    args = [
        "sim",
        "hold",
        "--posture",
        "bent",
        "--device",
        "pneumatic-lumbar",
        "--schedule",
        "on=2,off=8",
        "--out",
        str(out),
        "--quiet",
    ]
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False and summary["mujoco_warnings"] == 0
    for joint in ("waist", "hip_right", "hip_left"):
        change = summary[f"{joint}_servo_torque_change_Nm"]
        truth = summary[f"device_{joint}_torque_truth_Nm"]
        assert abs(truth) > 5.0
        assert change == pytest.approx(-truth, rel=0.02), joint
    # The device lifts the trunk: a large extension torque at the waist.
    assert summary["device_waist_torque_truth_Nm"] < -30.0
    # The feet carry the device's weight on top of the robot's.
    assert summary["foot_force_minus_robot_weight_N"] == pytest.approx(
        summary["device_weight_N"], rel=0.01
    )
    for name in ("hold.png", "device_truth.csv", "timeseries.csv", "config.yaml"):
        assert (out / name).is_file()
    check_snapshot(out / "snapshot.png", summary)


def test_ideal_device_static_check(tmp_path):
    profile = (
        TorquePoint(time_s=0.0, torque_Nm=0.0),
        TorquePoint(time_s=4.0, torque_Nm=0.0),
        TorquePoint(time_s=4.5, torque_Nm=30.0),
    )
    config = HoldConfig(duration_s=8.0, device=IdealTorqueConfig(profile=profile), snapshot=False)
    summary = run_hold(config, tmp_path / "hold", show_progress=False)
    waist = summary.joints["waist"]
    assert waist.device_torque_truth_Nm == pytest.approx(-30.0, abs=1e-6)
    assert waist.servo_torque_change_Nm == pytest.approx(30.0, rel=0.02)
    for side in ("right", "left"):
        hip = summary.joints[f"hip_{side}"]
        assert hip.device_torque_truth_Nm == pytest.approx(15.0, abs=1e-6)
        assert hip.servo_torque_change_Nm == pytest.approx(-15.0, rel=0.02)
    # The typed summary is what summary.json holds.
    on_disk = json.loads((tmp_path / "hold" / "summary.json").read_text())
    assert on_disk == json.loads(json.dumps(summary.as_json()))
    assert on_disk["waist_servo_torque_change_Nm"] == waist.servo_torque_change_Nm


def test_without_a_device_the_robot_holds_the_bent_posture(tmp_path):
    out = tmp_path / "hold"
    assert (
        main(
            [
                "sim",
                "hold",
                "--device",
                "none",
                "--duration",
                "3",
                "--no-snapshot",
                "--out",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False and summary["device"] is None
    assert summary["foot_force_minus_robot_weight_N"] == pytest.approx(0.0, abs=0.01 * 650)


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--device", "jetpack"], "'pneumatic-lumbar', 'passive-elastic', 'ideal-torque'"),
        (["--schedule", "on=8,off=2"], "out of order"),
        (["--device", "passive-elastic", "--schedule", "on=1"], "only the pneumatic-lumbar"),
        (["--load-kg-per-wrist", "-1"], "load_kg_per_wrist"),
    ],
)
def test_bad_hold_options_exit_2_and_write_nothing(tmp_path, capsys, args, expected):
    assert main(["sim", "hold", *args, "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and expected in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("device", "expected"),
    [
        ("{type: pneumatic-lumbar, target_pressure_MPa: -0.1}", "target_pressure_MPa"),
        ("{type: pneumatic-lumbar, frame: {mass_kg: -5}}", "mass_kg"),
        ("{type: passive-elastic, stiffness: 3}", "unknown key 'device.passive-elastic.stiffness'"),
        (
            "{type: pneumatic-lumbar, schedule: {events: [{time_s: 5, active: true}, "
            "{time_s: 1, active: false}]}}",
            "increasing",
        ),
    ],
)
def test_bad_device_config_exit_2_and_write_nothing(tmp_path, capsys, device, expected):
    config = tmp_path / "hold.yaml"
    config.write_text(f"device: {device}\n")
    assert main(["sim", "hold", "--config", str(config), "--out", str(tmp_path / "r")]) == 2
    assert expected in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
