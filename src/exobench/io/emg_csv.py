"""EMG in CSV: a time column and one column per channel (units in the header or volts)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from exobench.errors import DataFileError, repeated_names
from exobench.io.analog_data import AnalogData, unit_to_si
from exobench.io.input_file import require_input_file
from exobench.io.text_rows import numeric_row
from exobench.io.timeseries import write_timeseries_csv

MIN_EMG_RMS_V = 1e-7
"""An EMG channel's RMS is never below an amplifier's input noise (about 1 µV): below 0.1 µV,
the unit is wrong [V]."""

MAX_EMG_V = 1.0
"""Largest EMG reading taken as volts: ±10 mV at the skin, ×100 amplified at most [V]."""

_UNIT = re.compile(r"^(?P<name>.*?)\s*[\[(](?P<unit>[^\])]+)[\])]\s*$")


def read_emg_csv(path: Path | str, time_column: str = "time") -> AnalogData:
    """Read EMG channels from a CSV file.

    The time column is found by name (case-insensitive); the rate is the inverse of the median
    time step, and a time base whose steps vary by more than 5 % is an error (resample first).
    A unit in brackets after a channel name (``"ES_right [mV]"``) is converted to SI; without
    one, values are taken as volts.

    Raises:
        DataFileError: Missing file, no time column, garbled or cut rows, irregular sampling.
    """
    path = Path(path)
    require_input_file(path, "EMG file")
    lines = path.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    if len(lines) < 3:
        raise DataFileError(f"{path} holds fewer than two samples", hint="the file is truncated")
    header = [cell.strip() for cell in lines[0].split(",")]
    if len(header) == 1 and (";" in lines[0] or "\t" in lines[0]):
        separator = "semicolons" if ";" in lines[0] else "tabs"
        raise DataFileError(
            f"{path}: the columns are separated by {separator}, not commas",
            hint="save the EMG as comma-separated values (a point for the decimals)",
        )
    unnamed = [i + 1 for i, cell in enumerate(header) if not cell]
    if unnamed:
        raise DataFileError(
            f"{path}: column {unnamed[0]} of the header has no name (an index column?)",
            hint="name every column (time, then the channels), or drop the unnamed one",
        )
    lowered = [cell.lower() for cell in header]
    if time_column.lower() not in lowered:
        raise DataFileError(
            f"{path} has no {time_column!r} column (columns: {', '.join(header)})",
            hint="name the time column 'time' or pass its name",
        )
    time_index = lowered.index(time_column.lower())
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        rows.append(numeric_row(path, number, line.split(","), len(header), len(lines)))
    table = np.asarray(rows)
    bad = ~np.isfinite(table)
    if bad.any():
        row, column = (int(v) for v in np.argwhere(bad)[0])
        raise DataFileError(
            f"{path}: row {row + 2}, column '{header[column]}' is {table[row, column]}",
            hint="EMG needs a number in every cell: fill or cut the gap",
        )
    times = table[:, time_index]
    steps = np.diff(times)
    step = float(np.median(steps))
    if not step > 0 or np.max(np.abs(steps - step)) > 0.05 * step:
        raise DataFileError(
            f"{path}: the time column is not uniformly sampled (steps {steps.min():.3g} to "
            f"{steps.max():.3g} s)",
            hint="resample the EMG to a constant rate before reading it",
        )
    names, units, factors = [], [], []
    for column, cell in enumerate(header):
        if column == time_index:
            continue
        match = _UNIT.match(cell)
        name, unit = (match["name"], match["unit"]) if match else (cell, "V")
        factor, si_unit = unit_to_si(unit)
        if si_unit != "V":
            raise DataFileError(
                f"{path}: channel '{name}' is in '{unit}', not a voltage",
                hint="give EMG in V, mV or µV (in brackets after the name), or nothing for V",
            )
        names.append(name)
        units.append(si_unit)
        factors.append(factor)
    repeated = repeated_names(names)
    if repeated:
        raise DataFileError(
            f"{path}: channel {', '.join(repeated)} is named twice in the header",
            hint="give every channel its own name (rename or drop the copy)",
        )
    channels = [c for c in range(len(header)) if c != time_index]
    values = table[:, channels] * np.asarray(factors)[None, :]
    # Surface EMG stays within ±10 mV at the electrodes (±1 V after a ×100 amplifier at most);
    # volts beyond that are millivolts (or amplified data) read as volts.
    peak = float(np.max(np.abs(values))) if values.size else 0.0
    if peak > MAX_EMG_V:
        channel = names[int(np.argmax(np.max(np.abs(values), axis=0)))]
        raise DataFileError(
            f"{path}: channel '{channel}' reaches {peak:.3g} V, beyond any surface EMG "
            f"({MAX_EMG_V:g} V)",
            hint="the values are likely in mV: write the unit after the name, 'name [mV]'",
        )
    rms = np.sqrt(np.mean(values**2, axis=0)) if values.size else np.zeros(0)
    faint = np.flatnonzero((rms > 0) & (rms < MIN_EMG_RMS_V))
    if faint.size:
        channel = int(faint[0])
        raise DataFileError(
            f"{path}: channel '{names[channel]}' has an RMS of {rms[channel]:.3g} V, below any "
            f"EMG amplifier's noise floor ({MIN_EMG_RMS_V:g} V)",
            hint="the unit is likely wrong (volts labelled mV?): fix the unit after the name",
        )
    return AnalogData(tuple(names), values, 1.0 / step, tuple(units), float(times[0]))


def write_emg_csv(path: Path | str, emg: AnalogData) -> None:
    """Write EMG channels with a time column, units in the header (``"name [V]"``)."""
    header = [
        "time",
        *(f"{name} [{unit}]" for name, unit in zip(emg.names, emg.units, strict=True)),
    ]
    write_timeseries_csv(Path(path), header, np.column_stack([emg.times_s, emg.values]))
