"""The EMG side of each trial: envelopes, the noise floor, normalization (METHOD.md 2.3)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import IdentificationError
from exobench.human.emg import EmgEnvelope, process_emg, remove_noise_floor
from exobench.human.recordings import read_emg
from exobench.human.session import HumanSessionConfig
from exobench.io.file_context import naming_file

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SessionEnvelopes:
    """Every trial's EMG envelopes and the normalization that makes them activities.

    Attributes:
        envelopes: IEMG envelope of each trial (noise floor removed when asked for) [V].
        normalization_V: The envelope value that counts as activity 1, per channel [V].
    """

    envelopes: dict[str, EmgEnvelope]
    normalization_V: FloatArray


def session_envelopes(
    session: HumanSessionConfig, root: Path, say: Callable[[str], None]
) -> SessionEnvelopes:
    """Process every trial's EMG and find the normalization.

    The normalization is the MVC trial's maximum (``normalization: mvc``), else the maximum
    over the trials without the device (the thesis's).

    Args:
        session: The validated session.
        root: The folder the session's paths are relative to.
        say: Called with a line of text at each stage.

    Returns:
        The envelopes and the normalization.

    Raises:
        IdentificationError: If ``mvc`` normalization has no MVC file, or no trial is without
            the device.
    """
    settings = session.emg.settings
    channels = session.emg.channels
    floor = None
    if session.emg.rest is not None and settings.remove_noise_floor:
        with naming_file(root / session.emg.rest):
            rest = process_emg(read_emg(root / session.emg.rest), channels, settings)
        floor = np.mean(rest.values_V, axis=0)

    def envelope_of(path: Path) -> EmgEnvelope:
        with naming_file(path):
            envelope = process_emg(read_emg(path), channels, settings)
        if floor is None:
            return envelope
        values = remove_noise_floor(envelope.values_V, floor)
        return EmgEnvelope(envelope.names, envelope.times_s, values, envelope.quality)

    envelopes: dict[str, EmgEnvelope] = {}
    for trial in session.trials:
        say(f"{trial.name}: EMG")
        envelopes[trial.name] = envelope_of(root / trial.emg)
    no_device = [t for t in session.trials if not t.device]
    if not no_device:
        raise IdentificationError(
            "the session has no trial without the device: the EMG gains cannot be identified",
            hint="add a trial with device: false",
        )
    if settings.normalization == "mvc":
        if session.emg.mvc is None:
            raise IdentificationError("normalization 'mvc' needs emg.mvc, the MVC trial's file")
        normalization = np.max(envelope_of(root / session.emg.mvc).values_V, axis=0)
    else:
        normalization = np.max(np.vstack([envelopes[t.name].values_V for t in no_device]), axis=0)
    silent = [name for name, level in zip(channels, normalization, strict=True) if not level > 0]
    if silent:
        source = (
            "the MVC trial" if settings.normalization == "mvc" else "the trials without the device"
        )
        raise IdentificationError(
            f"EMG channel {', '.join(silent)} never rises above the rest recording's level in "
            f"{source}, so no activity can be normalized",
            hint="the rest file is louder than the lifts: check that emg.rest is a recording at "
            "rest, with the same electrodes and gain",
        )
    return SessionEnvelopes(envelopes, normalization)
