"""A recording's vertical: turned to z, and a wrong one refused."""

import numpy as np
import pytest

from exobench.errors import RetargetError
from exobench.human.recordings import read_markers
from exobench.io.marker_data import MarkerData
from exobench.retarget.retargeting import RetargetConfig, retarget_markers
from exobench.retarget.up_axis import _TO_Z_UP, to_z_up


@pytest.mark.parametrize("up", ["x", "y", "z", "-x", "-y", "-z"])
def test_each_axis_is_turned_to_z_by_a_rotation(up):
    axis = {"x": 0, "y": 1, "z": 2}[up[-1]]
    vector = np.zeros(3)
    vector[axis] = -1.0 if up.startswith("-") else 1.0
    np.testing.assert_allclose(to_z_up(vector, up), [0.0, 0.0, 1.0], atol=1e-15)
    rotation = _TO_Z_UP[up]
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(rotation) == pytest.approx(1.0)


@pytest.fixture(scope="module")
def stoop(stoop_5kg_session):
    return read_markers(stoop_5kg_session.parent / "stoop_5kg_nodevice_markers.trc")


def test_a_y_up_recording_retargets_as_its_z_up_original(stoop, jvrc):
    # The same trial written y-up (z-up turned by the inverse of the y → z rotation).
    y_up = stoop.positions_m @ _TO_Z_UP["y"]
    turned = MarkerData(stoop.names, y_up, stoop.rate_hz, stoop.first_time_s)
    original = retarget_markers(stoop, jvrc, RetargetConfig(frame_step=5))
    again = retarget_markers(turned, jvrc, RetargetConfig(frame_step=5, up_axis="y"))
    assert again.identification.marker_rms_m == pytest.approx(
        original.identification.marker_rms_m, rel=1e-6
    )
    np.testing.assert_allclose(
        again.trajectory.positions_rad, original.trajectory.positions_rad, atol=1e-6
    )
    # Taken as z-up, the y-up recording is a person whose legs are not below the trunk.
    with pytest.raises(RetargetError, match="its vertical is not z"):
        retarget_markers(turned, jvrc, RetargetConfig(frame_step=5))
