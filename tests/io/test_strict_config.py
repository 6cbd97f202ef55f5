"""The strict config base: no yes/no for a number, and one line per bad key."""

from pathlib import Path

import pytest
from pydantic import Field

from exobench.errors import ConfigError, ExobenchError
from exobench.io.config_file import StrictConfig, validate_config
from exobench.io.file_context import naming_file


class _Item(StrictConfig):
    mass_kg: float = Field(ge=0)


class _Example(StrictConfig):
    duration_s: float = 1.0
    seed: int | None = None
    enabled: bool = False
    items: tuple[_Item, ...] = Field(default=(), min_length=1)


def test_true_or_false_for_a_number_is_refused_and_named():
    for key in ("duration_s", "seed"):
        with pytest.raises(ConfigError, match=rf"x.yaml: {key}: a number is needed, not true"):
            validate_config(_Example, {key: True, "items": [{"mass_kg": 1}]}, "x.yaml")
    assert validate_config(_Example, {"enabled": True, "items": [{"mass_kg": 1}]}, "x").enabled


def test_a_bad_item_is_named_without_a_spurious_too_short():
    with pytest.raises(ConfigError) as error:
        validate_config(_Example, {"items": [{"mass_kg": -1}]}, "x.yaml")
    assert "items.0.mass_kg: Input should be greater than or equal to 0" in error.value.message
    assert "too short" not in error.value.message and "at least 1" not in error.value.message


def test_naming_file_puts_the_file_in_front_once(tmp_path):
    path = tmp_path / "trial_emg.csv"
    with pytest.raises(ExobenchError, match=rf"^{path}: channel 'x' is missing"), naming_file(path):
        raise ExobenchError("channel 'x' is missing")
    with pytest.raises(ExobenchError, match=r"^trial_emg.csv holds no rows$"), naming_file(path):
        raise ExobenchError("trial_emg.csv holds no rows")


class _Files(StrictConfig):
    table: Path
    other: Path | None = None


def test_relative_paths_in_a_config_file_are_from_its_folder(tmp_path, monkeypatch):
    from exobench.io.config_file import load_config

    folder = tmp_path / "configs"
    folder.mkdir()
    (folder / "c.yaml").write_text(f"table: data/t.csv\nother: {tmp_path / 'abs.csv'}\n")
    monkeypatch.chdir(tmp_path)
    config = load_config(_Files, folder / "c.yaml")
    assert config.table == folder / "data" / "t.csv"
    assert config.other == tmp_path / "abs.csv"
