"""Time series as CSV: one header row of named columns in SI units, one row per sample."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ExobenchError


def write_timeseries_csv(
    path: Path, columns: list[str] | tuple[str, ...], values: NDArray[np.float64]
) -> None:
    """Write a time series.

    Args:
        path: The CSV file.
        columns: Column names (Eurobench-style where they fit, units in the name).
        values: (samples x columns) array.
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or values.shape[1] != len(columns):
        raise ExobenchError(f"{len(columns)} columns named but the data has shape {values.shape}")
    with Path(path).open("w", encoding="utf-8", newline="\n") as handle:
        handle.write(",".join(columns) + "\n")
        handle.write(format_csv_rows(values))


def format_csv_rows(values: NDArray[np.float64]) -> str:
    """The rows of a (samples x columns) array as CSV text, each value ``%.9g``.

    The text ``np.savetxt(..., delimiter=",", fmt="%.9g")`` writes, formed from Python floats
    (``tolist``) in one pass: about twice as fast as ``savetxt``, which formats NumPy scalars
    row by row, and the run tables are the largest files a run writes.
    """
    if values.shape[0] == 0:
        return ""
    row = ",".join(["%.9g"] * values.shape[1]) + "\n"
    return "".join([row % tuple(r) for r in values.tolist()])


def read_timeseries_csv(path: Path) -> tuple[list[str], NDArray[np.float64]]:
    """Read a time series written by `write_timeseries_csv`.

    Returns:
        The column names and the (samples x columns) array.
    """
    with path.open(encoding="utf-8") as handle:
        columns = handle.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return columns, values
