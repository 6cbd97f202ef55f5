"""A trial checked as a person lifting: it moves, it stands upright, the plates carry it."""

import numpy as np
import pytest

from exobench.errors import DataFileError, ForcePlateMismatchError
from exobench.human.trial_plausibility import (
    GRAVITY_M_PER_S2,
    check_markers_move,
    check_plates_carry_body,
    check_upright,
)
from exobench.io.marker_data import MarkerData


def _person(frames: int = 100, sway_m: float = 0.1) -> MarkerData:
    """A head marker 1.4 m above two heel markers, swaying forwards."""
    base = np.array([[0.0, 0.0, 1.45], [0.0, 0.1, 0.05], [0.0, -0.1, 0.05]])
    positions = np.repeat(base[None], frames, axis=0)
    positions[:, 0, 0] += sway_m * np.sin(np.linspace(0, np.pi, frames))
    return MarkerData(("C7", "LHEE", "RHEE"), positions, 100.0)


def test_a_recording_that_never_moves_is_no_lift(tmp_path):
    check_markers_move(tmp_path / "t.trc", _person())
    with pytest.raises(DataFileError, match=r"no marker moves more than 1 mm"):
        check_markers_move(tmp_path / "t.trc", _person(sway_m=0.001))


def test_a_y_up_recording_is_refused_with_the_cause_named(tmp_path):
    person = _person()
    check_upright(tmp_path / "t.trc", person)
    lying = person.with_positions(person.positions_m[:, :, [0, 2, 1]])
    with pytest.raises(DataFileError, match=r"trunk's markers are -?0.\d\d m above") as error:
        check_upright(tmp_path / "t.trc", lying)
    assert "vertical axis is not z" in (error.value.hint or "")


def test_plates_must_carry_the_weight_within_a_quarter(tmp_path):
    mass = 85.0
    weight = mass * GRAVITY_M_PER_S2
    force = np.zeros((50, 3))
    force[:, 2] = weight * (1.0 + 0.2 * np.sin(np.linspace(0, 2 * np.pi, 50)))
    check_plates_carry_body(tmp_path / "g.mot", force, mass, "the subject")
    for wrong in (force * 1e-3, -force, force * 1.3):
        with pytest.raises(ForcePlateMismatchError, match=r"the subject weigh 833\.9 N"):
            check_plates_carry_body(tmp_path / "g.mot", wrong, mass, "the subject")
