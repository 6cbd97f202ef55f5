"""Third-party recordings (../shared/data) on JVRC-1: limits hold, planted soles do not slide, and
what the robot cannot do is named in the verdict."""

from pathlib import Path

import pytest

from exobench.human.recordings import read_markers
from exobench.retarget.retargeting import RetargetConfig, retarget_markers

MAPS = Path(__file__).parents[2] / "examples" / "marker_maps"


@pytest.mark.slow
def test_the_walk_is_refused_because_the_person_steps(data_dir, jvrc):
    markers = read_markers(data_dir / "kineticstoolkit/walk.c3d")
    config = RetargetConfig(marker_map=MAPS / "kineticstoolkit_walk.yaml", frame_step=4)
    result = retarget_markers(markers, jvrc, config)
    quality = result.quality
    assert quality.limit_violations == 0
    assert quality.foot_slip_max_m <= 0.002 and quality.self_collision_min_m >= 0.0
    assert "foot moves" in result.verdict and "cannot step" in result.verdict
    assert result.identification.marker_rms_m <= 0.02


@pytest.mark.slow
def test_the_seated_box_handling_is_refused_with_its_reasons(data_dir, jvrc):
    markers = read_markers(data_dir / "pyomeca/markers_analogs.c3d")
    config = RetargetConfig(marker_map=MAPS / "pyomeca_upper_body.yaml", frame_step=4)
    result = retarget_markers(markers, jvrc, config)
    assert result.quality.limit_violations == 0
    assert result.quality.foot_slip_max_m <= 0.002
    assert "no marker is on a leg" in result.verdict
