"""The calibration sweep identifies each joint's friction, offset and noise: the world's truth."""

import json

import numpy as np
import pytest

from exobench.cli import main
from exobench.estimation.joint_calibration import CalibrationError, identify_joint_friction
from exobench.experiments.calibration import CalibrationConfig, calibrate
from exobench.sim.config import (
    JointDynamics,
    JointDynamicsConfig,
    NoiseConfig,
    SimConfig,
    TorqueSensingConfig,
)
from exobench.sim.torque_sensing import MotorCurrentTorqueSensing

HRP4_LIKE = SimConfig(
    joints=JointDynamicsConfig(
        default=JointDynamics(frictionloss_Nm=1.0, damping_Nms_per_rad=0.5, armature_kgm2=0.1),
        joints={"WAIST_P": JointDynamics(frictionloss_Nm=2.5, damping_Nms_per_rad=1.0)},
    ),
    noise=NoiseConfig(seed=3, joint_torque_Nm=0.5),
    torque_sensing=TorqueSensingConfig(bias_Nm=0.3),
)


@pytest.fixture(scope="module")
def identified():
    config = CalibrationConfig(sim=HRP4_LIKE)
    run, found = calibrate(config, show_progress=False)
    return config, run, {f.joint: f for f in found}


def test_friction_offsets_and_noise_are_those_the_world_was_given(identified):
    config, run, found = identified
    assert not run.fall().fell
    assert len(found) == 32  # legs, waist, arms, neck; not the fingers
    robot = config.robot.load(True, 0.0)
    # The offsets the world drew for this robot from the noise seed (3).
    offsets = MotorCurrentTorqueSensing(HRP4_LIKE.torque_sensing, robot.n_joints, 3).bias_Nm
    for name, f in found.items():
        dynamics = HRP4_LIKE.joints.joints.get(name, HRP4_LIKE.joints.default)
        assert f.coulomb_Nm == pytest.approx(dynamics.frictionloss_Nm, rel=0.1), name
        assert f.viscous_Nms_per_rad == pytest.approx(dynamics.damping_Nms_per_rad, abs=0.3), name
        assert f.offset_Nm == pytest.approx(offsets[robot.joint_index(name)], abs=0.2), name
        assert f.noise_Nm == pytest.approx(0.5, rel=0.1), name
        # The threshold clears friction, offset and noise.
        assert f.threshold_Nm() > dynamics.frictionloss_Nm + 3 * 0.5
    # The armature shows where the links are light against it (arms, neck).
    for name in ("L_ELBOW_P", "R_SHOULDER_R", "NECK_Y"):
        assert found[name].armature_kgm2 == pytest.approx(0.1, rel=0.3), name


def test_a_floating_base_model_is_refused(jvrc):
    times = np.arange(100) * 0.005
    zeros = np.zeros((100, jvrc.n_joints))
    with pytest.raises(CalibrationError, match="on a stand"):
        identify_joint_friction(jvrc, times, zeros, zeros, ["WAIST_P"])


def test_calibrate_command_writes_its_files(tmp_path, capsys):
    out = tmp_path / "cal"
    config = tmp_path / "cal.yaml"
    config.write_text("duration_s: 10.0\n")
    assert main(["calibrate", "--config", str(config), "--out", str(out), "--quiet"]) == 0
    for name in (
        "config.yaml",
        "timeseries.csv",
        "calibration.json",
        "joints.csv",
        "calibration.png",
    ):
        assert (out / name).is_file(), name
    summary = json.loads((out / "calibration.json").read_text())
    # An ideal world: no friction, no noise.
    assert all(abs(j["coulomb_Nm"]) < 0.05 for j in summary["joints"].values())
    assert summary["joints"]["WAIST_P"]["configured"]["coulomb_Nm"] == 0.0
    assert "joints identified" in capsys.readouterr().out
