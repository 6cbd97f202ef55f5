"""What is retargeted: one trial of a human session, or a single C3D/TRC recording."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from exobench.errors import ConfigError, DataFileError, format_choices
from exobench.human.recordings import read_markers
from exobench.human.session import HumanSessionConfig, TrialConfig, load_session
from exobench.io.marker_data import MarkerData

MAX_LOAD_KG = 100.0
"""The heaviest load a recorded person is taken to hold [kg]: beyond it, a unit error."""

PERSON_MASS_KG = (20.0, 300.0)
"""The range of a recorded person's mass [kg]."""


@dataclass(frozen=True)
class Recording:
    """A person's marker recording and what the robot must carry with it.

    Attributes:
        name: The trial's or the file's name.
        markers: The markers.
        load_kg: The load the person held [kg].
        device: Whether the person wore the device.
        person_mass_kg: The person's mass [kg] (None: not known).
    """

    name: str
    markers: MarkerData
    load_kg: float
    device: bool
    person_mass_kg: float | None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.load_kg) and 0.0 <= self.load_kg <= MAX_LOAD_KG):
            raise ConfigError(
                f"{self.name}: a load of {self.load_kg} kg is not one a person lifts",
                hint=f"give the load in kg, 0 to {MAX_LOAD_KG:g} (--load-kg or the trial's "
                "load_kg)",
            )
        mass = self.person_mass_kg
        low, high = PERSON_MASS_KG
        if mass is not None and not (math.isfinite(mass) and low <= mass <= high):
            raise ConfigError(
                f"{self.name}: a person of {mass} kg is not one",
                hint=f"give the person's mass in kg, {low:g} to {high:g} (--person-mass-kg)",
            )


def session_recording(session_path: Path, trial: str) -> Recording:
    """One trial of a session (`session.yaml`).

    Raises:
        ConfigError: If the session has no such trial, or the trial has no markers.
    """
    session = load_session(session_path)
    chosen = find_marker_trial(session, session_path, trial)
    assert chosen.markers is not None
    markers = read_markers(session_path.parent / chosen.markers)
    return Recording(chosen.name, markers, chosen.load_kg, chosen.device, session.subject.mass_kg)


def find_marker_trial(session: HumanSessionConfig, session_path: Path, trial: str) -> TrialConfig:
    """The session's trial named `trial`, which must have markers to retarget.

    Raises:
        ConfigError: If the session has no such trial, or the trial has no markers.
    """
    names = [t.name for t in session.trials]
    chosen = next((t for t in session.trials if t.name == trial), None)
    if chosen is None:
        raise ConfigError(
            f"{session_path} has no trial '{trial}'", hint=f"trials: {format_choices(names)}"
        )
    if chosen.markers is None:
        raise ConfigError(
            f"trial '{trial}' has no markers file", hint="retargeting needs the trial's markers"
        )
    return chosen


def file_recording(
    path: Path, load_kg: float = 0.0, device: bool = False, person_mass_kg: float | None = None
) -> Recording:
    """A single C3D or TRC recording.

    Raises:
        DataFileError: If the file is not a C3D or TRC file.
    """
    if path.suffix.lower() not in (".c3d", ".trc"):
        raise DataFileError(
            f"{path} is neither a C3D nor a TRC file",
            hint="give a .c3d or .trc recording, or a session.yaml with --trial",
        )
    return Recording(path.stem, read_markers(path), load_kg, device, person_mass_kg)
