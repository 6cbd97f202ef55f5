"""The campaign config: axes, levels, grid and list, ids, and the errors of a bad campaign."""

import sys
from pathlib import Path

import pytest

from exobench.campaign.config import CampaignAxis, CampaignConfig, resolve_points
from exobench.campaign.point import point_id
from exobench.campaign.ray_cluster import require_ray
from exobench.campaign.settings import apply_setting
from exobench.cli import main
from exobench.errors import ConfigError, OptionalDependencyError
from exobench.evaluation.config import EvaluationConfig
from exobench.io.config_file import load_config, validate_config

SEEDS = {"name": "seed", "path": "sim.noise.seed", "values": [1, 2], "replicate": True}
LOADS = {
    "name": "load_kg",
    "values": [
        {"label": "2", "set": {"conditions.0.load_kg": 2}},
        {"label": "4", "set": {"conditions.0.load_kg": 4}},
    ],
}


def _campaign(**data):
    return validate_config(CampaignConfig, data, "test")


def test_apply_setting_puts_values_at_dotted_paths():
    data = {"a": {"b": 1}, "items": [{"x": 1}, {"x": 2}]}
    apply_setting(data, "a.b", 5)
    apply_setting(data, "items.1.x", {"deep": [1]})
    apply_setting(data, "new.key", 3)
    assert data == {"a": {"b": 5}, "items": [{"x": 1}, {"x": {"deep": [1]}}], "new": {"key": 3}}
    for path, message in (
        ("items.5.x", "no item 5"),
        ("items.x", "not an item index"),
        ("a.b.c", "single value"),
        ("a.0", "not a list"),
        ("a..b", "not a dotted path"),
    ):
        with pytest.raises(ValueError, match=message):
            apply_setting(data, path, 1)


def test_the_grid_is_every_combination_in_the_axes_order():
    config = _campaign(axes=[LOADS, SEEDS])
    points = resolve_points(config)
    assert [p.labels for p in points] == [
        {"load_kg": "2", "seed": "1"},
        {"load_kg": "2", "seed": "2"},
        {"load_kg": "4", "seed": "1"},
        {"load_kg": "4", "seed": "2"},
    ]
    assert [p.config.conditions[0].load_kg for p in points] == [2, 2, 4, 4]
    assert [p.config.sim.noise.seed for p in points] == [1, 2, 1, 2]
    # A "set" level whose label reads as a number is a number in the table; a seed stays one.
    assert points[3].columns == {"load_kg": 4.0, "seed": 2}
    assert len({p.id for p in points}) == 4
    assert config.factor_axes == ["load_kg"] and config.replicate_axes == ["seed"]


def test_an_explicit_list_runs_only_its_points():
    config = _campaign(axes=[LOADS, SEEDS], points=[{"load_kg": 4, "seed": 2}])
    (point,) = resolve_points(config)
    assert point.labels == {"load_kg": "4", "seed": "2"}
    assert point.config.conditions[0].load_kg == 4 and point.config.sim.noise.seed == 2


def test_a_point_id_is_its_resolved_config():
    a = EvaluationConfig(duration_s=9.0)
    same = EvaluationConfig.model_validate({"duration_s": 9})
    assert point_id(a) == point_id(same) and len(point_id(a)) == 16
    assert point_id(a) != point_id(EvaluationConfig(duration_s=9.5))
    # Two combinations that make one evaluation share its id (so it runs once).
    twice = _campaign(
        axes=[
            {
                "name": "noise",
                "values": [
                    {"label": "a", "set": {"sim.noise.seed": 0}},
                    {"label": "b", "set": {"render": True}},
                ],
            }
        ]
    )
    first, second = resolve_points(twice)
    assert first.id == second.id and first.labels != second.labels


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"axes": []}, "at least 1"),
        ({"axes": [{"name": "phase", "path": "duration_s", "values": [9]}]}, "column"),
        ({"axes": [{"name": "d", "values": [9]}]}, "need the axis's 'path'"),
        ({"axes": [{"name": "d", "path": "duration_s", "values": [9, 9]}]}, "repeat|twice|unique"),
        ({"axes": [{"name": "d", "path": "duration_s", "values": [[1, 2]]}]}, "needs a label"),
        (
            {"axes": [{"name": "d", "values": [{"label": "x y", "set": {"duration_s": 9}}]}]},
            "label",
        ),
        (
            {"axes": [{"name": "d", "values": [{"label": "x", "set": {"a..b": 9}}]}]},
            "dotted path",
        ),
        ({"axes": [SEEDS, SEEDS]}, "axis names"),
        ({"axes": [SEEDS], "points": [{"seed": 7}]}, "no level '7'"),
        ({"axes": [SEEDS, LOADS], "points": [{"seed": 1}]}, "missing"),
    ],
)
def test_a_malformed_campaign_is_one_clear_error(data, message):
    with pytest.raises(ConfigError, match=message):
        _campaign(**data)


def test_a_level_that_makes_no_valid_evaluation_names_its_point():
    config = _campaign(
        axes=[{"name": "duration", "path": "duration_s", "values": [9, -1]}],
    )
    with pytest.raises(ConfigError, match=r"campaign point 1 \(duration=-1\).*duration_s"):
        resolve_points(config)
    wrong = _campaign(axes=[{"name": "p", "path": "conditions.3.load_kg", "values": [1]}])
    with pytest.raises(ConfigError, match="no item 3"):
        resolve_points(wrong)
    unknown = _campaign(axes=[{"name": "p", "path": "device.no_such_key", "values": [1]}])
    with pytest.raises(ConfigError, match="no_such_key"):
        resolve_points(unknown)


def test_relative_paths_in_levels_are_taken_from_the_campaign_file(tmp_path):
    (tmp_path / "trial.csv").write_text("t\n")
    config = _campaign(
        axes=[
            {
                "name": "motion",
                "values": [
                    {
                        "label": "recorded",
                        "set": {"motion": {"trajectory": "trial.csv"}},
                    }
                ],
            }
        ]
    )
    (point,) = resolve_points(config, tmp_path)
    assert point.config.motion.trajectory == tmp_path / "trial.csv"


def test_the_example_campaign_is_24_points():
    examples = Path(__file__).parents[2] / "examples"
    config = load_config(CampaignConfig, examples / "campaign_devices.yaml")
    points = resolve_points(config, examples)
    assert len(points) == len({p.id for p in points}) == 24
    assert {p.config.device.type for p in points} == {"pneumatic-lumbar", "passive-elastic"}
    assert all(p.config.step1 == "playback" for p in points if p.labels["device"] == "passive")
    assert config.replicate_axes == ["seed"]


def test_config_schema_campaign(capsys):
    assert main(["config-schema", "campaign"]) == 0
    assert "axes" in capsys.readouterr().out


def test_without_ray_a_campaign_says_how_to_install_it(monkeypatch, tmp_path, capsys):
    # A module set to None in sys.modules is one that cannot be imported.
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(OptionalDependencyError, match=r"exobench\[ray\]"):
        require_ray()
    config = tmp_path / "campaign.yaml"
    config.write_text("axes: [{name: seed, path: sim.noise.seed, values: [1]}]\n")
    out = tmp_path / "out"
    assert main(["campaign", str(config), "--out", str(out)]) == 2
    assert "pip install 'exobench[ray]'" in capsys.readouterr().err
    assert not out.exists()


def test_axis_levels_normalize():
    axis = CampaignAxis(
        name="device",
        values=({"label": "passive", "set": {"device": {"type": "passive-elastic"}}},),
    )
    (level,) = axis.levels()
    assert level.label == "passive" and level.settings == {"device": {"type": "passive-elastic"}}


def test_a_level_label_written_as_a_number_is_that_label():
    axis = CampaignAxis(
        name="load",
        path="conditions.0.load_kg",
        values=({"label": 4, "value": 4.0}, {"label": "six", "value": 6.0}),
    )
    four, six = axis.levels()
    assert four.label == "4" and four.column == 4.0 and six.column == "six"
    with pytest.raises(ValueError, match="list or null needs a label"):
        CampaignAxis(name="x", path="duration_s", values=(None,))
    with pytest.raises(ValueError, match="label"):
        CampaignAxis(name="x", path="motion.trajectory", values=("a file with spaces.csv",))
