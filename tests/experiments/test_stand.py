import json

import numpy as np
import pytest

from exobench.cli import main
from exobench.experiments.stand import StandConfig, run_stand
from exobench.io.timeseries import read_timeseries_csv
from exobench.sim.config import NoiseConfig, SimConfig
from tests.rendering import check_snapshot


def test_short_stand_writes_a_complete_run_directory(tmp_path):
    out = tmp_path / "stand"
    summary = run_stand(StandConfig(duration_s=1.0, snapshot=False), out, show_progress=False)
    for name in ("config.yaml", "timeseries.csv", "truth.csv", "summary.json", "stand.png"):
        assert (out / name).is_file(), name
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["fell"] is False and on_disk["mujoco_warnings"] == 0
    assert on_disk == json.loads(json.dumps(summary.as_json()))
    assert on_disk["com_drift_m"] == summary.com_drift_m and summary.fall.fell is False
    columns, values = read_timeseries_csv(out / "timeseries.csv")
    assert columns[0] == "time_s" and "jointTorques_WAIST_P_Nm" in columns
    assert values.shape == (201, len(columns))
    np.testing.assert_allclose(np.diff(values[:, 0]), 0.005, atol=1e-9)
    # The resolved config runs again as it is.
    assert (
        main(
            [
                "sim",
                "stand",
                "--config",
                str(out / "config.yaml"),
                "--duration",
                "0.1",
                "--out",
                str(tmp_path / "again"),
                "--quiet",
            ]
        )
        == 0
    )


def test_two_runs_with_one_seed_give_identical_time_series(tmp_path):
    noise = NoiseConfig(
        seed=42, encoder_rad=1e-4, joint_torque_Nm=0.2, force_N=1.0, gyro_rad_s=1e-3
    )
    config = StandConfig(duration_s=1.0, snapshot=False, sim=SimConfig(noise=noise))
    run_stand(config, tmp_path / "a", show_progress=False)
    run_stand(config, tmp_path / "b", show_progress=False)
    for name in ("timeseries.csv", "truth.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_a_run_that_fails_midway_leaves_no_output(tmp_path, monkeypatch):
    from exobench.sim import plant

    calls = {"n": 0}
    original = plant.MujocoPlant.command

    def failing(self, command):
        calls["n"] += 1
        if calls["n"] == 50:
            raise KeyboardInterrupt
        original(self, command)

    monkeypatch.setattr(plant.MujocoPlant, "command", failing)
    with pytest.raises(KeyboardInterrupt):
        run_stand(StandConfig(duration_s=1.0, snapshot=False), tmp_path / "x", show_progress=False)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
@pytest.mark.parametrize("load", [0.0, 2.0])
def test_stands_for_30_s(tmp_path, load):
    out = tmp_path / "stand"
    args = [
        "sim",
        "stand",
        "--duration",
        "30",
        "--load-kg-per-wrist",
        str(load),
        "--out",
        str(out),
        "--quiet",
    ]
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False
    assert summary["com_drift_m"] < 0.01
    assert summary["mujoco_warnings"] == 0
    assert summary["total_mass_kg"] == pytest.approx(62.4 + 2 * load)
    assert abs(summary["foot_force_weight_error_pct"]) < 1.0
    check_snapshot(out / "snapshot.png", summary)
