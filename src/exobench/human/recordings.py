"""A trial's recordings, read by file type: markers, EMG, ground reaction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError, ForcePlateMismatchError
from exobench.human.dynamics import GroundWrench
from exobench.io.analog_data import AnalogData
from exobench.io.c3d import read_c3d
from exobench.io.emg_csv import read_emg_csv
from exobench.io.file_context import naming_file
from exobench.io.marker_data import MarkerData
from exobench.io.opensim_table import check_no_nan, read_opensim_table
from exobench.io.trc import read_trc


def read_markers(path: Path) -> MarkerData:
    """Markers from a C3D or TRC file (a subject prefix such as ``Derrick:`` removed)."""
    if path.suffix.lower() == ".c3d":
        return read_c3d(path).markers.without_prefix()
    return read_trc(path).without_prefix()


def read_emg(path: Path) -> AnalogData:
    """EMG from a C3D file's analogs or an EMG CSV file."""
    if path.suffix.lower() == ".c3d":
        return read_c3d(path).analogs
    return read_emg_csv(path)


COP_FREE_FORCE_N = 20.0
"""Below this force a plate carries no foot, and its centre of pressure may be missing [N]."""


def read_ground_wrench(path: Path, times_s: NDArray[np.float64]) -> GroundWrench:
    """The ground reaction of an OpenSim external-loads table, at ``times_s`` (linear)."""
    table = read_opensim_table(path)
    with naming_file(path):
        # The force and the free moment in every row; the centre of pressure may be NaN where
        # no foot is on the plate (no force, so no moment from it).
        check_no_nan(
            path,
            table,
            [f"ground_force_v{a}" for a in "xyz"] + [f"ground_torque_{a}" for a in "xyz"],
            "force plates need a force in every row",
        )
        force = np.column_stack([table.column(f"ground_force_v{a}") for a in "xyz"])
        cop = np.column_stack([table.column(f"ground_force_p{a}") for a in "xyz"])
        free = np.column_stack([table.column(f"ground_torque_{a}") for a in "xyz"])
    loaded_without_centre = np.isnan(cop).any(axis=1) & (
        np.linalg.norm(force, axis=1) > COP_FREE_FORCE_N
    )
    if loaded_without_centre.any():
        row = int(np.flatnonzero(loaded_without_centre)[0])
        raise DataFileError(
            f"{path}: row {row + 1} has a force of {np.linalg.norm(force[row]):.0f} N but no "
            "centre of pressure (NaN)",
            hint="a loaded plate needs its centre of pressure: fill the gap or export again",
        )
    if len(table.times_s) != len(times_s) or np.max(np.abs(table.times_s - times_s)) > 1e-6:
        # Interpolation would hold the first or last sample over a motion the plates did not
        # record: a misaligned plate file is refused, not clamped.
        step = float(np.median(np.diff(table.times_s))) if table.times_s.size > 1 else 0.0
        if times_s[0] < table.times_s[0] - step or times_s[-1] > table.times_s[-1] + step:
            raise ForcePlateMismatchError(
                f"{path}: the force plates cover {table.times_s[0]:.3f}–{table.times_s[-1]:.3f} "
                f"s, the motion {times_s[0]:.3f}–{times_s[-1]:.3f} s",
                hint="give the plates' file of this trial, on the motion's time base (or set "
                "force_plate_mismatch: warn to analyse the trial without them)",
            )
        force = np.column_stack([np.interp(times_s, table.times_s, c) for c in force.T])
        cop = np.column_stack([np.interp(times_s, table.times_s, c) for c in cop.T])
        free = np.column_stack([np.interp(times_s, table.times_s, c) for c in free.T])
    return GroundWrench.from_center_of_pressure(force, cop, free)
