"""OpenSim storage tables (`.mot` motions, `.sto` results), tab- or comma-separated."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ChannelNotFoundError, DataFileError, format_choices
from exobench.io.input_file import require_input_file
from exobench.io.plausibility import (
    ANGLE_LIMIT_RAD,
    check_angle_range,
    check_finite_or_missing,
    check_time_column,
)
from exobench.io.text_rows import numeric_row
from exobench.io.warnings import DataFileWarning

# Coordinate names OpenSim uses for translations; everything else in a motion in degrees is an
# angle. OpenSim decides from the model; without the model this suffix rule is the convention
# of its bundled models (pelvis_tx, thorax_ty, box_transX, ...).
_TRANSLATION_SUFFIXES = ("_tx", "_ty", "_tz", "transx", "transy", "transz")


@dataclass(frozen=True)
class OpenSimTable:
    """A table of named columns against time.

    Attributes:
        name: The table's name (first header line).
        columns: Column names, time excluded.
        times_s: (samples,) time [s].
        values: (samples x columns) values in SI units (angles in radians).
        header: The header's key=value lines.
    """

    name: str
    columns: tuple[str, ...]
    times_s: NDArray[np.float64]
    values: NDArray[np.float64]
    header: dict[str, str]

    def column(self, name: str) -> NDArray[np.float64]:
        """One column.

        Raises:
            ChannelNotFoundError: No such column (the message lists those there are).
        """
        try:
            return self.values[:, self.columns.index(name)]
        except ValueError:
            raise ChannelNotFoundError(
                f"column {name!r} is not in table {self.name!r}",
                hint=f"columns present: {format_choices(list(self.columns), limit=40)}",
            ) from None

    @property
    def rate_hz(self) -> float:
        """Sampling rate from the median time step [Hz]."""
        return float(1.0 / np.median(np.diff(self.times_s)))


def is_translation(column: str) -> bool:
    """Whether an OpenSim coordinate name is a translation (by its suffix)."""
    lowered = column.lower()
    return lowered.endswith(_TRANSLATION_SUFFIXES) or lowered.endswith("_force")


def _split(line: str) -> list[str]:
    line = line.rstrip("\r\n")
    cells = line.split("\t") if "\t" in line else line.split(",")
    while cells and not cells[-1].strip():
        cells.pop()
    return [cell.strip() for cell in cells]


def read_opensim_table(path: Path | str) -> OpenSimTable:
    """Read an OpenSim `.mot` or `.sto` file.

    Angles in a table whose header says ``inDegrees=yes`` are converted to radians (columns
    that are translations, by their names, are left in metres). A file with fewer rows than its
    ``nRows`` declares reads with a `DataFileWarning`; a row cut short is an error.

    Raises:
        DataFileError: Missing file, no ``endheader``, a garbled or cut row.
    """
    path = Path(path)
    require_input_file(path, "OpenSim table")
    lines = path.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    try:
        end = next(
            i for i, line in enumerate(lines) if line.strip().lower().startswith("endheader")
        )
    except StopIteration:
        raise DataFileError(
            f"{path} has no 'endheader' line", hint="not an OpenSim table, or its header is cut"
        ) from None
    header_cells = [_split(line) for line in lines[:end]]
    name = header_cells[0][0] if header_cells and header_cells[0] else path.stem
    header: dict[str, str] = {}
    for cells in header_cells:
        if cells and "=" in cells[0]:
            key, _, value = cells[0].partition("=")
            header[key.strip()] = value.strip()
    columns = _split(lines[end + 1]) if end + 1 < len(lines) else []
    if not columns or columns[0].lower() != "time":
        raise DataFileError(
            f"{path}: the line after endheader must name the columns, starting with 'time'",
            hint="the file is garbled",
        )
    rows = []
    for number, line in enumerate(lines[end + 2 :], start=end + 3):
        cells = _split(line)
        if not cells:
            continue
        rows.append(numeric_row(path, number, cells, len(columns), len(lines)))
    if not rows:
        raise DataFileError(f"{path} holds no rows", hint="the file is truncated")
    table = np.asarray(rows)
    declared_columns = header.get("nColumns")
    if declared_columns is not None and declared_columns != str(len(columns)):
        raise DataFileError(
            f"{path}: the header's nColumns is {declared_columns} but the table has "
            f"{len(columns)} columns",
            hint="fix nColumns, or export the table again",
        )
    declared = header.get("nRows")
    if declared is not None and not declared.isdigit():
        raise DataFileError(
            f"{path}: the header's nRows={declared} is not a row count",
            hint="fix nRows, or export the table again",
        )
    if declared is not None and int(declared) < len(rows):
        raise DataFileError(
            f"{path}: the header's nRows is {declared} but the file holds {len(rows)} rows",
            hint="fix nRows, or export the table again",
        )
    check_finite_or_missing(path, table, "the table", columns)
    check_time_column(path, table[:, 0], None)
    values = table[:, 1:]
    names = tuple(columns[1:])
    degrees = header.get("inDegrees")
    if degrees is not None and degrees.lower() not in ("yes", "no"):
        raise DataFileError(
            f"{path}: inDegrees={degrees} is neither yes nor no", hint="write inDegrees=yes or no"
        )
    if declared is not None and int(declared) > len(rows):
        # Cut at a row's end (shared test tables are cut so): read, with a warning, once the
        # file is otherwise sound.
        warnings.warn(
            f"{path.name}: header declares {declared} rows, the file holds {len(rows)}",
            DataFileWarning,
            stacklevel=2,
        )
    angular = np.array([not is_translation(c) for c in names], dtype=bool)
    if (degrees or "no").lower() == "yes":
        values = values.copy()
        values[:, angular] = np.deg2rad(values[:, angular])
    return OpenSimTable(name, names, table[:, 0], values, header)


def check_no_nan(
    path: Path, table: OpenSimTable, columns: tuple[str, ...] | list[str], why: str
) -> None:
    """No NaN in the given columns of a table (NaN is a gap: allowed where a reader fills it).

    Raises:
        DataFileError: Naming the first NaN's column and row.
    """
    for name in columns:
        gaps = np.flatnonzero(np.isnan(table.column(name)))
        if gaps.size:
            raise DataFileError(
                f"{path}: column '{name}' is NaN at row {int(gaps[0]) + 1}",
                hint=f"{why}: fill or cut the gap",
            )


def read_motion(path: Path | str) -> OpenSimTable:
    """Read an OpenSim motion (`.mot` of coordinates) and check its angles are radians now.

    Raises:
        DataFileError: As `read_opensim_table`, or an angle past a full turn (degrees in a file
            that says ``inDegrees=no``).
    """
    table = read_opensim_table(path)
    check_no_nan(Path(path), table, table.columns, "a motion needs every coordinate at every row")
    angular = [i for i, c in enumerate(table.columns) if not is_translation(c)]
    check_angle_range(
        Path(path), tuple(table.columns[i] for i in angular), table.values[:, angular]
    )
    if (table.header.get("inDegrees") or "no").lower() == "yes" and angular:
        # Radians read as degrees: every value within a full turn in radians (2π, that is
        # 6.3°) is no body's motion in degrees.
        peak_deg = float(np.degrees(np.max(np.abs(table.values[:, angular]))))
        if 0.0 < peak_deg < ANGLE_LIMIT_RAD:
            raise DataFileError(
                f"{path}: inDegrees=yes, but no angle passes {peak_deg:.3g}°: the values are "
                "likely radians",
                hint="set inDegrees=no in the header (or convert the angles to degrees)",
            )
    return table


def write_opensim_table(
    path: Path | str,
    name: str,
    columns: list[str] | tuple[str, ...],
    times_s: NDArray[np.float64],
    values: NDArray[np.float64],
    in_degrees: bool = False,
) -> None:
    """Write a tab-separated OpenSim table (version 1 header).

    Args:
        path: The `.mot` or `.sto` file.
        name: The table's name.
        columns: Column names, time excluded.
        times_s: (samples,) time [s].
        values: (samples x columns) values in SI units; with `in_degrees` the angular columns
            are written in degrees (as OpenSim's IK writes motions).
        in_degrees: Write angles in degrees.
    """
    values = np.array(values, dtype=float)
    if in_degrees:
        angular = np.array([not is_translation(c) for c in columns])
        values[:, angular] = np.rad2deg(values[:, angular])
    lines = [
        name,
        "version=1",
        f"nRows={len(times_s)}",
        f"nColumns={len(columns) + 1}",
        f"inDegrees={'yes' if in_degrees else 'no'}",
        "endheader",
        "time\t" + "\t".join(columns),
    ]
    for time, row in zip(times_s, values, strict=True):
        lines.append(f"{time:.6f}\t" + "\t".join(f"{v:.9g}" for v in row))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
