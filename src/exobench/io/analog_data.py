"""Analog channels (EMG, force-plate voltages, ...) sampled at one rate, in SI units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ChannelNotFoundError, DataFileError, format_choices

# Factors from the unit strings found in C3D and CSV headers to SI.
_TO_SI: dict[str, tuple[float, str]] = {
    "v": (1.0, "V"),
    "mv": (1e-3, "V"),
    "uv": (1e-6, "V"),
    "µv": (1e-6, "V"),
    "μv": (1e-6, "V"),
    "n": (1.0, "N"),
    "nm": (1.0, "N·m"),
    "n.m": (1.0, "N·m"),
    "nmm": (1e-3, "N·m"),
    "n.mm": (1e-3, "N·m"),
    "mm": (1e-3, "m"),
    "cm": (1e-2, "m"),
    "m": (1.0, "m"),
    "mm/s²": (1e-3, "m/s²"),
    "mm/s2": (1e-3, "m/s²"),
    "m/s²": (1.0, "m/s²"),
    "m/s2": (1.0, "m/s²"),
}


def unit_to_si(unit: str) -> tuple[float, str]:
    """The factor that converts a value in `unit` to SI, and the SI unit.

    Unknown units (including an empty string) are kept as they are, with a factor of 1.
    """
    key = unit.strip().replace(" ", "").lower()
    return _TO_SI.get(key, (1.0, unit.strip()))


@dataclass(frozen=True)
class AnalogData:
    """Analog channels of one trial.

    Attributes:
        names: Channel names.
        values: (samples x channels) values in SI units (`units`).
        rate_hz: Sampling rate [Hz].
        units: SI unit of each channel (as recorded where it is not a known unit).
        first_time_s: Time of the first sample [s].
    """

    names: tuple[str, ...]
    values: NDArray[np.float64]
    rate_hz: float
    units: tuple[str, ...]
    first_time_s: float = 0.0

    def __post_init__(self) -> None:
        values = np.asarray(self.values, dtype=float)
        if values.ndim != 2 or values.shape[1] != len(self.names):
            raise DataFileError(
                f"analog array of shape {values.shape} does not match {len(self.names)} names"
            )
        if len(self.units) != len(self.names):
            raise DataFileError(f"{len(self.units)} units given for {len(self.names)} channels")
        if not self.rate_hz > 0:
            raise DataFileError(f"analog rate must be positive, got {self.rate_hz} Hz")
        values.setflags(write=False)
        object.__setattr__(self, "values", values)

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.values.shape[0])

    @property
    def times_s(self) -> NDArray[np.float64]:
        """Time of each sample [s]."""
        return self.first_time_s + np.arange(self.n_samples) / self.rate_hz

    def index(self, name: str) -> int:
        """Column of a channel.

        Raises:
            ChannelNotFoundError: No such channel (the message lists those there are).
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise ChannelNotFoundError(
                f"channel {name!r} is not in the recording",
                hint=f"channels present: {format_choices(list(self.names), limit=60)}",
            ) from None

    def channel(self, name: str) -> NDArray[np.float64]:
        """The samples of one channel."""
        return self.values[:, self.index(name)]

    def select(self, names: list[str] | tuple[str, ...]) -> AnalogData:
        """The named channels only, in that order."""
        columns = [self.index(name) for name in names]
        return AnalogData(
            tuple(names),
            self.values[:, columns],
            self.rate_hz,
            tuple(self.units[c] for c in columns),
            self.first_time_s,
        )
