"""Joint trajectories with named joints, saved and loaded as CSV."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ExobenchError, UnknownJointError, format_choices
from exobench.io.file_context import naming_file
from exobench.io.input_file import require_input_file
from exobench.io.timeseries import read_timeseries_csv, write_timeseries_csv

FloatArray = NDArray[np.float64]
PREFIX, SUFFIX = "jointAngles_", "_rad"


class TrajectoryError(ExobenchError):
    """A trajectory file or array is malformed."""


@dataclass(frozen=True)
class JointTrajectory:
    """Joint angles sampled over time.

    Attributes:
        times_s: Sample times, strictly increasing [s].
        joint_names: Names of the columns of ``positions_rad``.
        positions_rad: (samples x joints) joint angles [rad].
        phases: Named phases as (name, start time, end time) [s], e.g. lift, hold, lower.
    """

    times_s: FloatArray
    joint_names: tuple[str, ...]
    positions_rad: FloatArray
    phases: tuple[tuple[str, float, float], ...] = field(default=())

    def __post_init__(self) -> None:
        times = np.asarray(self.times_s, dtype=float)
        positions = np.asarray(self.positions_rad, dtype=float)
        if times.ndim != 1 or times.size < 2:
            raise TrajectoryError("a trajectory needs at least two samples")
        if np.any(np.diff(times) <= 0):
            raise TrajectoryError("trajectory times must increase strictly")
        if positions.shape != (times.size, len(self.joint_names)):
            raise TrajectoryError(
                f"positions have shape {positions.shape}, expected "
                f"({times.size}, {len(self.joint_names)})"
            )
        if not np.all(np.isfinite(positions)):
            raise TrajectoryError("trajectory positions must be finite")

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample [s]."""
        return float(self.times_s[-1] - self.times_s[0])

    def columns(self, names: tuple[str, ...] | list[str]) -> FloatArray:
        """The positions of some joints, in the given order.

        Raises:
            UnknownJointError: If a name is not in the trajectory.
        """
        missing = [n for n in names if n not in self.joint_names]
        if missing:
            raise UnknownJointError(
                f"joint(s) {', '.join(missing)} not in the trajectory",
                hint=f"it has {format_choices(self.joint_names)}",
            )
        index = [self.joint_names.index(n) for n in names]
        return np.asarray(self.positions_rad[:, index], dtype=float)

    def save(self, path: Path) -> None:
        """Write as CSV: ``time_s`` and ``jointAngles_<joint>_rad`` columns."""
        columns = ["time_s", *(f"{PREFIX}{n}{SUFFIX}" for n in self.joint_names)]
        write_timeseries_csv(path, columns, np.column_stack([self.times_s, self.positions_rad]))

    @classmethod
    def load(cls, path: Path) -> JointTrajectory:
        """Read a CSV written by `save`.

        Raises:
            TrajectoryError: If the file is missing or its columns are not joint angles.
        """
        require_input_file(path, "trajectory file", TrajectoryError)
        if not path.read_bytes().strip():
            raise TrajectoryError(
                f"{path} is empty", hint="write trajectories with JointTrajectory.save"
            )
        try:
            columns, values = read_timeseries_csv(path)
        except (ValueError, UnicodeDecodeError) as error:
            raise TrajectoryError(f"{path}: not a numeric CSV table: {error}") from None
        if columns[0] != "time_s" or not all(
            c.startswith(PREFIX) and c.endswith(SUFFIX) for c in columns[1:]
        ):
            raise TrajectoryError(
                f"{path}: columns must be time_s then {PREFIX}<joint>{SUFFIX}",
                hint="write trajectories with JointTrajectory.save",
            )
        names = tuple(c[len(PREFIX) : -len(SUFFIX)] for c in columns[1:])
        with naming_file(path):
            return cls(values[:, 0], names, values[:, 1:])
