"""The subject's skeletal model: segment dimensions from the height or from the markers."""

from __future__ import annotations

from pathlib import Path

from exobench.errors import DataFileError
from exobench.human.anthropometry import dimensions_from_height
from exobench.human.body import HumanModel, build_human_model
from exobench.human.marker_dimensions import dimensions_from_markers
from exobench.human.recordings import read_markers
from exobench.human.session import HumanSessionConfig


def subject_model(session: HumanSessionConfig, root: Path) -> HumanModel:
    """The Dumas 2007 model of the session's subject.

    Args:
        session: The validated session.
        root: The folder the session's paths are relative to.

    Returns:
        The model, scaled from the first trial's markers when ``scale_from_markers`` is set,
        else from the height and mass tables.

    Raises:
        DataFileError: If scaling from markers is asked for and no trial has markers.
    """
    subject = session.subject
    if subject.scale_from_markers:
        first = next((t for t in session.trials if t.markers), None)
        if first is None or first.markers is None:
            raise DataFileError("scale_from_markers needs a trial with markers")
        dimensions = dimensions_from_markers(
            read_markers(root / first.markers), subject.height_m, subject.mass_kg, subject.sex
        )
    else:
        dimensions = dimensions_from_height(subject.height_m, subject.mass_kg, subject.sex)
    return build_human_model(dimensions)
