import json

import pytest

from exobench import __version__
from exobench.cli import build_parser, main


def _error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("exobench: error: ")
    return err[0]


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert __version__ in capsys.readouterr().out


@pytest.mark.parametrize(
    "command",
    [
        [],
        ["robot"],
        ["robot", "info"],
        ["sim"],
        ["sim", "stand"],
        ["sim", "hold"],
        ["run"],
        ["demo"],
        ["evaluate"],
        ["validate"],
        ["calibrate"],
        ["report"],
        ["bench"],
        ["config-schema"],
    ],
)
def test_every_subcommand_has_help(command, capsys):
    with pytest.raises(SystemExit) as exit_info:
        build_parser().parse_args([*command, "--help"])
    assert exit_info.value.code == 0
    assert "usage: exobench" in capsys.readouterr().out


def test_robot_info_lists_joints_masses_and_sensors(capsys):
    assert main(["robot", "info"]) == 0
    out = capsys.readouterr().out
    for text in ("JVRC-1", "62.400 kg", "WAIST_P", "right ankle 6-axis F/T", "gsensor", "R_KNEE_S"):
        assert text in out


def test_robot_info_of_another_urdf(capsys):
    from exobench.robot.jvrc1 import jvrc1_description

    assert main(["robot", "info", "--urdf", str(jvrc1_description().urdf)]) == 0
    assert "jvrc1" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["robot", "info", "--urdf", "missing.urdf"], "URDF not found"),
        (["sim", "stand", "--load-kg-per-wrist", "-2"], "load_kg_per_wrist"),
        (["sim", "stand", "--duration", "0"], "duration_s"),
        (["sim", "stand", "--urdf", "missing.urdf"], "URDF not found"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, args, expected):
    out = tmp_path / "run"
    if args[0] == "sim":
        args = [*args, "--out", str(out), "--quiet"]
    assert main(args) == 2
    assert expected in _error_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_missing_mesh_exit_2_and_nothing_written(tmp_path, capsys):
    from exobench.robot.jvrc1 import jvrc1_description

    source = jvrc1_description().urdf
    urdf = tmp_path / "robot.urdf"
    # Absolute mesh paths, one of them broken.
    text = source.read_text().replace("package://jvrc_description/", f"{source.parents[1]}/")
    urdf.write_text(text.replace("R_KNEE_S.dae", "R_KNEE_GONE.dae", 1))
    out = tmp_path / "run"
    assert main(["sim", "stand", "--urdf", str(urdf), "--duration", "0.1", "--out", str(out)]) == 2
    assert "R_KNEE_GONE.dae" in _error_line(capsys)
    assert not out.exists()
    assert main(["robot", "info", "--urdf", str(urdf)]) == 2
    assert "R_KNEE_GONE.dae" in _error_line(capsys)


def test_unknown_config_key_exit_2(tmp_path, capsys):
    config = tmp_path / "c.yaml"
    config.write_text("duration_s: 1\nload_per_wrist: 2\n")
    assert main(["sim", "stand", "--config", str(config), "--out", str(tmp_path / "r")]) == 2
    assert "unknown key 'load_per_wrist'" in _error_line(capsys)
    assert not (tmp_path / "r").exists()


def test_unknown_joint_in_config_exit_2(tmp_path, capsys):
    config = tmp_path / "c.yaml"
    config.write_text(
        "duration_s: 1\nsim:\n  servo:\n    joints:\n"
        "      WAIST_Q: {kp_Nm_per_rad: 10, kd_Nms_per_rad: 1}\n"
    )
    assert main(["sim", "stand", "--config", str(config), "--out", str(tmp_path / "r")]) == 2
    line = _error_line(capsys)
    assert "WAIST_Q" in line and "valid joints" in line
    assert not (tmp_path / "r").exists()


def test_existing_output_is_refused(tmp_path, capsys):
    (tmp_path / "r").mkdir()
    assert main(["sim", "stand", "--duration", "0.1", "--out", str(tmp_path / "r")]) == 2
    assert "exists already" in _error_line(capsys)


@pytest.mark.parametrize(
    "experiment",
    ["stand", "hold", "run", "evaluate", "validate", "calibrate", "contact", "contact-sweep"],
)
def test_config_schema_is_json(capsys, experiment):
    assert main(["config-schema", experiment]) == 0
    schema = json.loads(capsys.readouterr().out)
    key = {"validate": "cases", "contact-sweep": "count"}.get(experiment, "duration_s")
    assert key in schema["properties"]


@pytest.mark.slow
def test_bench_writes_the_figures(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "--out", str(out)]) == 0
    figures = json.loads(out.read_text())
    for key in (
        "mujoco_step_us",
        "pinocchio_rnea_us",
        "stand_realtime_factor",
        "retarget_frames_per_s",
        "contact_step_us",
        "contact_free_step_us",
        "contact_step_us_three",
        "contact_step_us_three_p99",
        "mujoco_only_realtime_factor",
        "evaluation_realtime_factor",
        "overhead_ratio",
        "overhead_ratio_per_physics_step",
        "campaign_points_per_hour_1",
        "campaign_points_per_hour_2",
        "campaign_speedup_2_workers",
        "campaign_worker_peak_rss_MiB",
    ):
        assert figures[key] > 0
    # Step 1 and three replays, credited two steps: the ratio is at least twice the loop's own.
    assert figures["evaluation_simulated_passes"] == 4
    assert figures["overhead_ratio"] == pytest.approx(
        2 * figures["overhead_ratio_per_physics_step"]
    )
