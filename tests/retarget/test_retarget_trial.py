"""A synthetic person's lift retargeted to JVRC-1 carrying the load and the device, end to end."""

import json

import numpy as np
import pytest

from exobench.cli import main
from exobench.devices.config import LumbarFrameConfig
from exobench.devices.lumbar_frame import LumbarFrameMechanism
from exobench.retarget.recording import session_recording
from exobench.retarget.retargeting import RetargetConfig, retarget_markers
from exobench.retarget.robot_loads import WornDeviceMass, robot_load_kg, with_load_and_device


@pytest.fixture(scope="module")
def session(stoop_10kg_session):
    return stoop_10kg_session


@pytest.fixture(scope="module")
def stoop(session, jvrc):
    recording = session_recording(session, "stoop_10kg_device")
    load = robot_load_kg(recording.load_kg, recording.person_mass_kg, jvrc.total_mass_kg)
    robot = with_load_and_device(jvrc, load, WornDeviceMass())
    return robot, retarget_markers(recording.markers, robot, RetargetConfig(frame_step=2))


def test_the_load_keeps_its_share_of_body_weight(jvrc):
    assert robot_load_kg(10.0, 75.0, 62.4) == pytest.approx(8.32)
    device = LumbarFrameConfig()
    robot = with_load_and_device(jvrc, 8.0, WornDeviceMass())
    assert robot.total_mass_kg == pytest.approx(jvrc.total_mass_kg + 8.0 + device.mass_kg)


def test_the_worn_masses_are_the_simulated_devices(jvrc):
    # The retargeting plans balance with the masses the simulated device adds in MuJoCo.
    device = LumbarFrameMechanism(jvrc, LumbarFrameConfig())
    masses = {m.name: m.mass_kg for m in WornDeviceMass().point_masses()}
    assert masses["device_back"] == pytest.approx(device.frame_mass_kg)
    assert masses["device_right_arm"] == pytest.approx(device.arm_mass_kg)
    assert masses["device_left_arm"] == pytest.approx(device.arm_mass_kg)


def test_stoop_lift_is_feasible_and_close_to_the_person(stoop):
    robot, result = stoop
    quality = result.quality
    assert result.verdict == "ok", result.verdict
    assert result.identification.marker_rms_m <= 0.02
    assert np.nanmax(result.identification.fit.residuals_m) <= 0.04
    assert quality.limit_violations == 0 and quality.velocity_violations == 0
    assert quality.torque_joint == "WAIST_P" and quality.torque_ratio_max <= 1.0
    assert quality.com_margin_min_m >= 0.01 and quality.zmp_margin_min_m >= 0.01
    assert quality.foot_slip_max_m <= 0.002 and quality.foot_penetration_max_m <= 0.001
    assert quality.self_collision_min_m >= 0.0
    # The person's legs are longer than the robot's, the pelvis narrower: scales say so.
    scales = result.identification.morphing.scales
    assert scales["thigh"] > 1.0 and scales["shank"] > 1.0
    # The robot bends as the person does: the waist flexes by tens of degrees mid-trial.
    waist = result.trajectory.positions_rad[:, robot.joint_names.index("WAIST_P")]
    assert np.degrees(waist.max() - waist[0]) > 20.0
    assert result.trajectory.times_s[-1] == pytest.approx(
        result.time_scale * (quality.frames - 1) / result.rate_hz
    )


def test_cli_writes_the_run_directory(session, tmp_path):
    out = tmp_path / "retarget"
    args = ["retarget", str(session), "--trial", "stoop_10kg_nodevice", "--frame-step", "4"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    for name in ("trajectory.csv", "summary.json", "person_and_robot.png", "balance.png"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    for key in (
        "marker_rms_m",
        "marker_max_m",
        "morphing",
        "limit_violations",
        "velocity_violations",
        "com_margin_min_m",
        "zmp_margin_min_m",
        "foot_slip_max_m",
        "self_collision_min_m",
        "frames",
        "frames_per_s",
        "verdict",
    ):
        assert key in summary, key
    assert summary["source"]["device"] is False and summary["frames"] == 125


def test_bad_inputs_are_one_line_and_write_nothing(session, tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["retarget", str(session), "--trial", "nope", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no trial 'nope'" in err and "stoop_10kg_device" in err and err.count("\n") == 1
    assert main(["retarget", str(session), "--out", str(out)]) == 2
    assert "--trial" in capsys.readouterr().err
    marker_map = tmp_path / "map.yaml"
    marker_map.write_text("markers:\n  RASI: RASI\n")
    trc = session.parent / "stoop_10kg_device_markers.trc"
    assert main(["retarget", str(trc), "--markers", str(marker_map), "--out", str(out)]) == 2
    assert "is not in the marker map" in capsys.readouterr().err
    text = tmp_path / "x.txt"
    text.write_text("")
    assert main(["retarget", str(text), "--out", str(out)]) == 2
    assert "neither a C3D nor a TRC" in capsys.readouterr().err
    assert not out.exists()


def test_a_person_who_steps_is_named_in_the_verdict():
    from exobench.retarget.retargeting import moving_feet

    frames = 50
    positions = np.zeros((frames, 4, 3))
    positions[:, 0, 0] = np.linspace(0.0, 0.3, frames)  # RHEE walks 30 cm forward
    positions[:, 1, 0] = 0.2  # RTOE still
    positions[:, 2, 2] = np.linspace(0.0, 0.5, frames)  # LHEE lifted, not moved on the floor
    positions[10, 3] = np.nan  # LTOE with a gap
    # Markers count by the link they are on, not by their names.
    links = ["R_ANKLE_P_S", "R_ANKLE_P_S", "L_ANKLE_P_S", "L_ANKLE_P_S"]
    soles = {"right": "R_ANKLE_P_S", "left": "L_ANKLE_P_S"}
    moved = moving_feet(links, soles, positions, 0.03)
    assert list(moved) == ["right"]
    assert moved["right"][0] == pytest.approx(0.3) and moved["right"][1] == frames - 1
