"""Plausibility of a trial as a person lifting: it moves, it stands upright, the plates carry it.

The readers (`io/plausibility.py`) check a file against its own header. These check a trial
against the body the session describes: a recording whose markers never move, one whose vertical
axis is not z (the person would lie on the floor), or force plates that do not carry the person's
weight would each still give a moment and a verdict, with no sign that the input is wrong.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError, ForcePlateMismatchError
from exobench.io.marker_data import MarkerData

GRAVITY_M_PER_S2 = 9.81

MIN_MOTION_M = 0.02
"""A lift moves some marker at least this far over the trial [m]."""

MIN_UPRIGHT_M = 0.5
"""How far the trunk's markers stand above the feet's, at least, along z [m]."""

UPPER_MARKERS = ("C7", "CLAV", "RSHO", "LSHO", "RFHD", "LFHD", "RBHD", "LBHD", "T10", "STRN")
"""Plug-in-Gait markers on the trunk and the head."""

FOOT_MARKERS = ("RHEE", "LHEE", "RTOE", "LTOE", "RANK", "LANK")
"""Plug-in-Gait markers on the feet."""

WEIGHT_TOLERANCE = 0.25
"""Largest relative gap between the plates' mean vertical force and the body's weight [-]."""


def check_markers_move(path: Path, markers: MarkerData) -> None:
    """Some marker moves by `MIN_MOTION_M` over the trial (a static trial is no lift).

    Raises:
        DataFileError: Naming the file and the largest range of motion.
    """
    positions = markers.positions_m
    if not np.isfinite(positions).any():
        raise DataFileError(
            f"{path}: no marker is seen in any of its {markers.n_frames} frames (every sample "
            "missing or flagged invalid)",
            hint="export the recording again with its labelled markers",
        )
    if positions.shape[0] < 2:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a marker never seen: all NaN
        ranges = np.nanmax(positions, axis=0) - np.nanmin(positions, axis=0)
        largest = float(np.nanmax(np.linalg.norm(ranges, axis=1))) if ranges.size else 0.0
    if not largest >= MIN_MOTION_M:
        raise DataFileError(
            f"{path}: no marker moves more than {largest * 1000:.3g} mm over the trial's "
            f"{markers.n_frames} frames: a static recording, not a lift",
            hint="give the trial's lift recording (every frame, not a repeated one)",
        )


def check_upright(path: Path, markers: MarkerData) -> None:
    """The trunk's markers are above the feet's along z (the person stands, z is up).

    Only the Plug-in-Gait names are looked at; a recording without them is not checked.

    Raises:
        DataFileError: Naming the file and the height found.
    """
    upper = [n for n in UPPER_MARKERS if n in markers.names]
    feet = [n for n in FOOT_MARKERS if n in markers.names]
    if not upper or not feet:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # frames where none of them is seen
        trunk = np.nanmean(np.stack([markers.marker(n)[:, 2] for n in upper]), axis=0)
        foot = np.nanmean(np.stack([markers.marker(n)[:, 2] for n in feet]), axis=0)
        height = float(np.nanmedian(trunk - foot))
    if not height >= MIN_UPRIGHT_M:
        raise DataFileError(
            f"{path}: the trunk's markers are {height:.2f} m above the feet's along z, not a "
            "standing person's",
            hint="the recording's vertical axis is not z (y-up or another lab frame): rotate "
            "it to z-up before the analysis",
        )


def check_plates_carry_body(
    path: Path, force_N: NDArray[np.float64], mass_kg: float, what: str
) -> None:
    """The plates' mean vertical force is the weight of the person with the load and device.

    Over a lift that starts and ends at rest the centre of mass does not accelerate on average,
    so the plates must carry the weight.

    Args:
        path: The force plates' file.
        force_N: (frames x 3) ground reaction force, z up [N].
        mass_kg: The person with the load and the device [kg].
        what: The masses summed, for the message.

    Raises:
        ForcePlateMismatchError: Naming the force found and the weight expected.
    """
    weight = mass_kg * GRAVITY_M_PER_S2
    vertical = float(np.mean(force_N[:, 2]))
    if not abs(vertical - weight) <= WEIGHT_TOLERANCE * weight:
        raise ForcePlateMismatchError(
            f"{path}: the plates carry {vertical:.4g} N on average, but {what} weigh "
            f"{weight:.4g} N",
            hint="check the plates' units (N), the vertical axis's sign (z up), that every "
            "foot is on a plate and that the plates were zeroed (or set force_plate_mismatch: "
            "warn to analyse the trial without them)",
        )
