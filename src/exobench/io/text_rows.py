"""One row of numbers from a text recording (TRC, OpenSim table, EMG CSV), checked."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from exobench.errors import DataFileError


def numeric_row(
    path: Path,
    number: int,
    cells: list[str],
    expected: int,
    last_line: int,
    allow_extra: bool = False,
    empty_as_nan: bool = False,
) -> list[float]:
    """The first `expected` cells of a row as floats.

    Args:
        path: The file (for the message).
        number: The row's line number, counted from 1.
        cells: The row, split.
        expected: How many values a complete row has.
        last_line: The file's last line number (a short last row is a cut file).
        allow_extra: Accept cells past `expected` (TRC writers pad rows).
        empty_as_nan: Read an empty cell as NaN (a missing marker) instead of an error.

    Raises:
        DataFileError: The row is short, too long or holds something that is not a number.
    """
    if len(cells) < expected or (len(cells) > expected and not allow_extra):
        if len(cells) > expected:
            where = "a row has too many values"
        else:
            where = "the last row is cut" if number == last_line else "a row is incomplete"
        raise DataFileError(
            f"{path}, line {number}: {len(cells)} of {expected} values ({where})",
            hint="the file is truncated or garbled; export it again",
        )
    try:
        return [
            np.nan if empty_as_nan and not cell.strip() else float(cell)
            for cell in cells[:expected]
        ]
    except ValueError as exc:
        raise DataFileError(
            f"{path}, line {number}: {exc}", hint="the file is garbled; export it again"
        ) from exc
