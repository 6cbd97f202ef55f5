"""Marker maps: the built-in set, a YAML map with aliases and placements, clear errors."""

import pytest

from exobench.errors import ConfigError, MarkerMapError
from exobench.human.anthropometry import dimensions_from_height
from exobench.human.marker_placement import default_marker_placements
from exobench.retarget.marker_map import MarkerMap, load_marker_map
from tests.retarget.helpers import JVRC1_LANDMARKS


def test_the_synthetic_subjects_markers_map_without_a_file():
    names = tuple(default_marker_placements(dimensions_from_height(1.75, 75.0, "male")))
    landmarks = load_marker_map(None).landmarks(names, JVRC1_LANDMARKS)
    assert set(landmarks) == set(names)
    assert landmarks["RKNE"] == JVRC1_LANDMARKS["RKNE"]


def test_a_yaml_map_aliases_places_and_ignores(tmp_path):
    path = tmp_path / "map.yaml"
    path.write_text(
        "markers:\n"
        "  R.ASIS: RASI\n"
        "  Sacrum: {link: PELVIS_S, offset_m: [-0.12, 0.0, 0.06]}\n"
        "ignore: [Ref1]\n"
    )
    landmarks = load_marker_map(path).landmarks(("R.ASIS", "Sacrum", "Ref1"), JVRC1_LANDMARKS)
    assert list(landmarks) == ["R.ASIS", "Sacrum"]
    assert landmarks["R.ASIS"] == JVRC1_LANDMARKS["RASI"]
    assert landmarks["Sacrum"].link == "PELVIS_S" and landmarks["Sacrum"].offset_m[0] == -0.12


def test_unmapped_markers_and_unknown_landmarks_are_named():
    mapping = MarkerMap(markers={"R.ASIS": "RASI", "Knee": "KNEEPAD"})
    with pytest.raises(MarkerMapError, match=r"'L\.ASIS' is not in the marker map"):
        mapping.landmarks(("R.ASIS", "L.ASIS"), JVRC1_LANDMARKS)
    with pytest.raises(MarkerMapError, match="'Knee' maps to unknown landmark 'KNEEPAD'"):
        mapping.landmark("Knee", JVRC1_LANDMARKS)
    # Without a map, a name outside the built-in set is an error too.
    with pytest.raises(MarkerMapError, match="'Derrick:RKNE'"):
        MarkerMap().landmark("Derrick:RKNE", JVRC1_LANDMARKS)


def test_a_malformed_map_file_is_a_config_error(tmp_path):
    path = tmp_path / "map.yaml"
    path.write_text("markers:\n  Sacrum: {link: PELVIS_S, offset: [0, 0, 0]}\n")
    with pytest.raises(ConfigError):
        load_marker_map(path)
