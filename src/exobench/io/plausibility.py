"""Plausibility gates between reading a recording and using it: metadata checked against data.

A file's header can lie: a TRC recorded in millimetres says ``m``, a ``DataRate`` disagrees with
the Time column, a motion in degrees says ``inDegrees=no``. Read at face value, such a file
still yields numbers (marker errors of hundreds of metres, moments of thousands of N·m) and a
confident verdict. These checks compare what the header says with what the numbers imply and
refuse the file, naming it, the contradiction and the likely cause.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError
from exobench.io.analog_data import unit_to_si

FloatArray = NDArray[np.float64]

RATE_TOLERANCE = 0.02
"""Largest relative gap between a declared rate and the time column's [-]."""

BODY_EXTENT_M = (0.1, 4.0)
"""Range of a person's marker spread in one frame (bounding-box diagonal), typically [m]."""

FRAME_EXTENT_M = (0.02, 20.0)
"""Range no single frame's spread leaves: markers a body apart, inside a laboratory [m]."""

MAX_STEP_JITTER = 0.5
"""How much longer than the usual one a time step may be before frames count as missing [-]."""

MARKER_SPEED_MAX_M_PER_S = 40.0
"""No marker on a body moves faster (a pitcher's hand reaches about 25 m/s) [m/s]."""

LENGTH_UNITS = (("millimetres", 1e-3), ("centimetres", 1e-2), ("metres", 1.0))
"""The units marker files come in, and their size in metres."""

ANGLE_LIMIT_RAD = 2.0 * np.pi
"""No body coordinate in radians goes past a full turn; past it, the values are degrees."""


def check_time_column(
    path: Path, times_s: FloatArray, declared_rate_hz: float | None, rate_name: str = "rate"
) -> None:
    """The time column increases at a steady step, which matches the declared rate.

    Args:
        path: The file (for the message).
        times_s: Its time column [s].
        declared_rate_hz: The rate its header declares (None: it declares none) [Hz].
        rate_name: The header's name for the rate (``DataRate``), for the message.

    Raises:
        DataFileError: If the declared rate is no rate, time goes backwards, stalls or jumps
            (frames missing), or the rates disagree.
    """
    if declared_rate_hz is not None and not (
        np.isfinite(declared_rate_hz) and declared_rate_hz > 0
    ):
        raise DataFileError(
            f"{path}: the header's {rate_name} {declared_rate_hz:g} Hz is not a sampling rate",
            hint=f"give {rate_name} as the frames per second (a positive number)",
        )
    times = np.asarray(times_s, dtype=float)
    finite = times[np.isfinite(times)]
    if finite.size < 2:
        return
    steps = np.diff(finite)
    if np.any(steps <= 0):
        row = int(np.flatnonzero(steps <= 0)[0]) + 2
        raise DataFileError(
            f"{path}: time does not increase (at sample {row}: {finite[row - 2]:g} s then "
            f"{finite[row - 1]:g} s)",
            hint="the rows are out of order or repeated; export the recording again",
        )
    step = float(np.median(steps))
    jumps = np.flatnonzero(steps > (1.0 + MAX_STEP_JITTER) * step)
    if jumps.size:
        row = int(jumps[0]) + 1
        raise DataFileError(
            f"{path}: time jumps from {finite[row - 1]:g} s to {finite[row]:g} s after sample "
            f"{row} ({jumps.size} such gaps; the step is {step:g} s elsewhere)",
            hint="frames are missing: export the whole recording, with every frame",
        )
    if declared_rate_hz is None:
        return
    measured = 1.0 / step
    if abs(measured - declared_rate_hz) > RATE_TOLERANCE * declared_rate_hz:
        raise DataFileError(
            f"{path}: the header's {rate_name} is {declared_rate_hz:g} Hz but the time column "
            f"steps at {measured:.4g} Hz",
            hint=f"fix {rate_name} (or the time column) so that they agree",
        )


def check_finite_or_missing(
    path: Path, values: FloatArray, what: str, columns: Sequence[str] = ()
) -> None:
    """No infinite value (NaN is a missing sample, allowed).

    Args:
        path: The file (for the message).
        values: (samples x ...) the values; a sample's values are flattened in ``columns``'
            order.
        what: What the values are ("the marker table").
        columns: The name of each of a sample's values, for the message (optional).

    Raises:
        DataFileError: Naming the first infinite cell's sample (and column).
    """
    array = np.asarray(values, dtype=float)
    bad = np.isinf(array.reshape(array.shape[0], -1)) if array.size else np.zeros((0, 0), bool)
    if bad.any():
        sample, column = (int(v) for v in np.argwhere(bad)[0])
        where = f", column {columns[column]!r}" if column < len(columns) else ""
        raise DataFileError(
            f"{path}: {what} has an infinite value at sample {sample + 1}{where}",
            hint="remove or fill the sample",
        )


def check_marker_extent(path: Path, positions_m: FloatArray, units: str) -> None:
    """The markers of a frame spread over a body's size, in the units the header declares.

    The spread is each frame's bounding-box diagonal over the markers it sees, its median over
    the frames with at least three markers.

    Raises:
        DataFileError: If the spread is no body's: the likely unit named.
    """
    positions = np.asarray(positions_m, dtype=float)
    seen = np.isfinite(positions).all(axis=2)
    spreads, frames = [], []
    for frame in range(positions.shape[0]):
        points = positions[frame, seen[frame]]
        if points.shape[0] >= 3:
            spreads.append(float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))))
            frames.append(frame)
    if not spreads:
        return
    values = np.asarray(spreads)
    spread = float(np.median(values))
    low, high = BODY_EXTENT_M
    if not low <= spread <= high:
        # The spread in the file's own numbers, and the length unit that makes it a body.
        raw = spread / unit_to_si(units)[0]
        likely = [
            (name, raw * factor) for name, factor in LENGTH_UNITS if low <= raw * factor <= high
        ]
        hint = (
            f"the data are likely in {likely[0][0]} ({likely[0][1]:.2f} m): fix the Units"
            if likely
            else "no length unit makes them a body: the data are not marker positions"
        )
        raise DataFileError(
            f"{path}: read in '{units}', the markers spread over {spread:.3g} m, no body's size "
            f"({low:g}–{high:g} m)",
            hint=hint,
        )
    least, most = FRAME_EXTENT_M
    wrong = np.flatnonzero((values < least) | (values > most))
    if wrong.size:
        raise DataFileError(
            f"{path}: {wrong.size} frames have markers {values[wrong[0]]:.3g} m apart (the first "
            f"of them is frame {frames[int(wrong[0])] + 1}), which no body in a laboratory is",
            hint="the data section is corrupted; export the recording again",
        )


def check_angle_range(path: Path, names: tuple[str, ...], values: FloatArray) -> None:
    """Angles in radians stay within a full turn (else they are degrees read as radians).

    Args:
        path: The file (for the message).
        names: The angular columns' names.
        values: (samples x columns) those columns, in radians.

    Raises:
        DataFileError: Naming the column and its largest value.
    """
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return
    peaks = np.nanmax(np.abs(values), axis=0)
    worst = int(np.argmax(peaks))
    if peaks[worst] > ANGLE_LIMIT_RAD:
        raise DataFileError(
            f"{path}: angle '{names[worst]}' reaches {peaks[worst]:.4g} rad, past a full turn",
            hint="the angles are likely in degrees: set inDegrees=yes in the header",
        )


def check_marker_speed(
    path: Path, names: tuple[str, ...], positions_m: FloatArray, rate_hz: float
) -> None:
    """No marker leaps between two frames faster than a body moves (corrupted samples do).

    Args:
        path: The file (for the message).
        names: The markers' names.
        positions_m: (frames x markers x 3) positions [m]; NaN where a marker is not seen.
        rate_hz: The frame rate [Hz].

    Raises:
        DataFileError: Naming the marker and the frame of the first leap.
    """
    positions = np.asarray(positions_m, dtype=float)
    if positions.shape[0] < 2:
        return
    with np.errstate(invalid="ignore"):
        speeds = np.linalg.norm(np.diff(positions, axis=0), axis=2) * rate_hz
    fast = np.argwhere(np.nan_to_num(speeds) > MARKER_SPEED_MAX_M_PER_S)
    if fast.size:
        frame, marker = (int(v) for v in fast[0])
        raise DataFileError(
            f"{path}: marker '{names[marker]}' leaps {speeds[frame, marker] / rate_hz:.3g} m "
            f"between frames {frame + 1} and {frame + 2} ({speeds[frame, marker]:.3g} m/s; "
            f"{len(fast)} such leaps), faster than any body moves",
            hint="the data section is corrupted, or the marker's label swaps: export the "
            "recording again, or fix the labels",
        )
