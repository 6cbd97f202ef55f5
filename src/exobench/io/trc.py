"""TRC marker files (OpenSim and most mocap software), tab- or comma-separated."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from exobench.errors import DataFileError, format_choices, repeated_names
from exobench.io.analog_data import unit_to_si
from exobench.io.input_file import require_input_file
from exobench.io.marker_data import MarkerData
from exobench.io.plausibility import (
    check_finite_or_missing,
    check_marker_extent,
    check_marker_speed,
    check_time_column,
)
from exobench.io.text_rows import numeric_row
from exobench.io.warnings import DataFileWarning


def _split(line: str) -> list[str]:
    line = line.rstrip("\r\n")
    return line.split("\t") if "\t" in line else line.split(",")


def read_trc(path: Path | str) -> MarkerData:
    """Read a TRC file into metres.

    Empty cells become NaN (missing markers). A file with fewer frames than its header declares
    is read with a `DataFileWarning`; a row cut in the middle is an error.

    Raises:
        DataFileError: The file is missing, its header is not TRC, or a row is incomplete.
    """
    path = Path(path)
    require_input_file(path, "TRC file")
    lines = path.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    if len(lines) < 5 or not lines[0].startswith("PathFileType"):
        raise DataFileError(
            f"{path} is not a TRC file (no PathFileType header)", hint="export the markers as TRC"
        )
    keys = [k.strip() for k in _split(lines[1])]
    values = [v.strip() for v in _split(lines[2])]
    header = dict(zip(keys, values, strict=False))
    try:
        rate = float(header["DataRate"])
        declared = int(header["NumFrames"])
        n_markers = int(header["NumMarkers"])
        units = header.get("Units", "mm")
    except (KeyError, ValueError) as exc:
        raise DataFileError(
            f"{path}: the TRC header lacks DataRate, NumFrames or NumMarkers ({exc})",
            hint="the file is garbled; export it again",
        ) from exc
    names = [n.strip() for n in _split(lines[3])[2:] if n.strip()]
    if len(names) != n_markers:
        raise DataFileError(
            f"{path}: the header declares {n_markers} markers but names {len(names)}",
            hint="the file is garbled; export it again",
        )
    repeated = repeated_names(names)
    if repeated:
        raise DataFileError(
            f"{path}: marker {format_choices(repeated)} is named twice in the header",
            hint="give every marker its own name (rename or drop the copy)",
        )
    scale, si_unit = unit_to_si(units)
    if si_unit != "m":
        raise DataFileError(
            f"{path}: the TRC header's Units '{units}' is not a length unit",
            hint="give Units as mm, cm or m",
        )
    expected = 2 + 3 * n_markers
    rows = []
    for number, line in enumerate(lines[5:], start=6):
        cells = _split(line)
        if not any(cell.strip() for cell in cells):
            continue
        rows.append(
            numeric_row(
                path, number, cells, expected, len(lines), allow_extra=True, empty_as_nan=True
            )
        )
    if not rows:
        raise DataFileError(f"{path} holds no frames", hint="the file is truncated")
    table = np.asarray(rows)
    if len(rows) > declared:
        raise DataFileError(
            f"{path}: the header's NumFrames is {declared} but the file holds {len(rows)} frames",
            hint="fix NumFrames, or export the recording again",
        )
    # Columns: frame number, time, then x, y, z of each marker.
    check_finite_or_missing(
        path,
        table,
        "the marker table",
        ["Frame#", "Time", *(f"{n} {a}" for n in names for a in "XYZ")],
    )
    check_time_column(path, table[:, 1], rate, "DataRate")
    positions = table[:, 2:].reshape(len(rows), n_markers, 3) * scale
    check_marker_extent(path, positions, units)
    check_marker_speed(path, tuple(names), positions, rate)
    if len(rows) < declared:
        # Files cut short at a row's end are common (shared test recordings are cut to keep
        # them small); what they hold is right, so they are read, with a warning (given once
        # the file is otherwise sound, so that an error comes alone).
        warnings.warn(
            f"{path.name}: header declares {declared} frames, the file holds {len(rows)}",
            DataFileWarning,
            stacklevel=2,
        )
    first_time = float(table[0, 1]) if np.isfinite(table[0, 1]) else 0.0
    return MarkerData(tuple(names), positions, rate, first_time, declared)


def write_trc(path: Path | str, markers: MarkerData, missing: str = "") -> None:
    """Write markers as a tab-separated TRC file in millimetres.

    Args:
        path: The file to write.
        markers: The markers.
        missing: What a NaN cell becomes: empty (the usual TRC) or ``"NaN"``, which OpenSim's
            reader needs when the last marker of a row is missing (it drops trailing empty
            cells).
    """
    path = Path(path)
    n = len(markers.names)
    header = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
        "\tOrigNumFrames",
        f"{markers.rate_hz:g}\t{markers.rate_hz:g}\t{markers.n_frames}\t{n}\tmm\t"
        f"{markers.rate_hz:g}\t1\t{markers.n_frames}",
        "Frame#\tTime\t" + "\t".join(f"{name}\t\t" for name in markers.names),
        "\t\t" + "\t".join(f"X{i + 1}\tY{i + 1}\tZ{i + 1}" for i in range(n)),
        "",
    ]
    lines = header
    millimetres = markers.positions_m * 1000.0
    for frame, time in enumerate(markers.times_s):
        cells = [missing if np.isnan(v) else f"{v:.5f}" for v in millimetres[frame].reshape(-1)]
        lines.append(f"{frame + 1}\t{time:.6f}\t" + "\t".join(cells))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
