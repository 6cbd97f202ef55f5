import pytest

from exobench.errors import ConfigError, RunDirectoryError
from exobench.experiments.stand import StandConfig
from exobench.io.config_file import load_config
from exobench.io.run_directory import run_directory
from exobench.io.timeseries import read_timeseries_csv, write_timeseries_csv


def test_a_successful_run_directory_appears_whole(tmp_path):
    target = tmp_path / "run"
    with run_directory(target) as partial:
        (partial / "summary.json").write_text("{}")
        assert not target.exists()
    assert (target / "summary.json").is_file()
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_a_failed_run_leaves_nothing(tmp_path):
    target = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt), run_directory(target) as partial:
        (partial / "summary.json").write_text("{}")
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_an_existing_folder_is_not_overwritten_unless_asked(tmp_path):
    target = tmp_path / "run"
    target.mkdir()
    (target / "old").write_text("x")
    with pytest.raises(RunDirectoryError, match="exists"), run_directory(target):
        pass
    with run_directory(target, overwrite=True) as partial:
        (partial / "new").write_text("y")
    assert [p.name for p in target.iterdir()] == ["new"]


def test_timeseries_round_trip(tmp_path):
    import numpy as np

    values = np.random.default_rng(0).normal(size=(5, 3))
    write_timeseries_csv(tmp_path / "t.csv", ["time_s", "a_N", "b_m"], values)
    columns, back = read_timeseries_csv(tmp_path / "t.csv")
    assert columns == ["time_s", "a_N", "b_m"]
    np.testing.assert_allclose(back, values, rtol=1e-8)


def test_unknown_config_key_names_the_key(tmp_path):
    path = tmp_path / "stand.yaml"
    path.write_text("duration_s: 2\nsim:\n  physics_dt: 0.001\n")
    with pytest.raises(ConfigError, match=r"unknown key 'sim\.physics_dt'"):
        load_config(StandConfig, path)


def test_malformed_yaml_is_a_config_error(tmp_path):
    path = tmp_path / "stand.yaml"
    path.write_text("duration_s: [2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(StandConfig, path)
