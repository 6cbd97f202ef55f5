from pathlib import Path

import pytest

from exobench.errors import ConfigError, RunDirectoryError
from exobench.experiments.stand import StandConfig
from exobench.io.config_file import load_config
from exobench.io.run_directory import MARKER, check_new_run_directory, run_directory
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


def test_an_existing_run_directory_is_replaced_only_when_asked(tmp_path):
    target = tmp_path / "run"
    with run_directory(target) as partial:
        (partial / "old").write_text("x")
    assert (target / MARKER).is_file()
    with pytest.raises(RunDirectoryError, match="exists"), run_directory(target):
        pass
    with run_directory(target, overwrite=True) as partial:
        (partial / "new").write_text("y")
    assert sorted(p.name for p in target.iterdir()) == [MARKER, "new"]


def test_overwrite_never_replaces_a_folder_exobench_did_not_write(tmp_path):
    target = tmp_path / "recordings"
    target.mkdir()
    (target / "trial.c3d").write_text("precious")
    with pytest.raises(RunDirectoryError, match="not one"), run_directory(target, overwrite=True):
        pass
    assert (target / "trial.c3d").read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["recordings"]


def test_overwrite_never_replaces_the_current_folder_or_one_above(tmp_path, monkeypatch):
    with run_directory(tmp_path / "run") as partial:
        (partial / "a").write_text("x")
    inside = tmp_path / "run" / "deeper"
    inside.mkdir()
    for cwd, out in ((tmp_path / "run", "."), (inside, "..")):
        monkeypatch.chdir(cwd)
        with pytest.raises(RunDirectoryError, match="current folder or one above"):
            check_new_run_directory(Path(out), overwrite=True)
    assert (tmp_path / "run" / "a").is_file()


def test_an_output_that_holds_an_input_is_refused(tmp_path):
    with run_directory(tmp_path / "run") as partial:
        (partial / "session.yaml").write_text("x")
    with pytest.raises(RunDirectoryError, match="holds the run's input"):
        check_new_run_directory(tmp_path / "run", True, [tmp_path / "run" / "session.yaml"])
    assert (tmp_path / "run" / "session.yaml").is_file()


def test_a_failed_run_removes_the_parents_it_created(tmp_path):
    target = tmp_path / "a" / "b" / "run"
    with pytest.raises(RuntimeError), run_directory(target) as partial:
        assert partial.parent == tmp_path / "a" / "b"
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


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
