"""Marker trajectories: named 3-D points sampled at one rate, in metres, NaN where unseen."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ChannelNotFoundError, DataFileError, format_choices


@dataclass(frozen=True)
class MarkerData:
    """Marker positions of one trial.

    Attributes:
        names: Marker names, one per column of `positions_m`.
        positions_m: (frames x markers x 3) positions [m] in the laboratory frame; NaN where a
            marker was not seen.
        rate_hz: Sampling rate [Hz].
        first_time_s: Time of the first frame [s].
        declared_frames: Frame count the file's header declared, when it had one (it may
            differ from the frames present in a cut file).
    """

    names: tuple[str, ...]
    positions_m: NDArray[np.float64]
    rate_hz: float
    first_time_s: float = 0.0
    declared_frames: int | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        positions = np.asarray(self.positions_m, dtype=float)
        if positions.ndim != 3 or positions.shape[2] != 3 or positions.shape[1] != len(self.names):
            raise DataFileError(
                f"marker array of shape {positions.shape} does not match {len(self.names)} names"
            )
        if not self.rate_hz > 0:
            raise DataFileError(f"marker rate must be positive, got {self.rate_hz} Hz")
        positions.setflags(write=False)
        object.__setattr__(self, "positions_m", positions)

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.positions_m.shape[0])

    @property
    def times_s(self) -> NDArray[np.float64]:
        """Time of each frame [s]."""
        return self.first_time_s + np.arange(self.n_frames) / self.rate_hz

    def index(self, name: str) -> int:
        """Column of a marker.

        Raises:
            ChannelNotFoundError: The marker is not recorded (the message lists those that are).
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise ChannelNotFoundError(
                f"marker {name!r} is not in the recording",
                hint=f"markers present: {format_choices(list(self.names), limit=60)}",
            ) from None

    def marker(self, name: str) -> NDArray[np.float64]:
        """(frames x 3) positions of one marker [m]."""
        return self.positions_m[:, self.index(name), :]

    def select(self, names: list[str] | tuple[str, ...]) -> MarkerData:
        """The same trial with only the named markers, in that order."""
        columns = [self.index(name) for name in names]
        return MarkerData(
            tuple(names), self.positions_m[:, columns, :], self.rate_hz, self.first_time_s
        )

    def without_prefix(self) -> MarkerData:
        """Names with a subject prefix (``"Derrick:C7"`` → ``"C7"``) removed."""
        names = tuple(name.split(":")[-1] for name in self.names)
        if len(set(names)) != len(names):
            raise DataFileError("removing the subject prefixes would make marker names collide")
        return MarkerData(names, self.positions_m, self.rate_hz, self.first_time_s)

    def with_positions(self, positions_m: NDArray[np.float64]) -> MarkerData:
        """The same markers with new positions (after gap filling, filtering, ...)."""
        return MarkerData(
            self.names, positions_m, self.rate_hz, self.first_time_s, self.declared_frames
        )
