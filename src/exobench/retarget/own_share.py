"""The person's own share of the lumbar moment along a trial, on the retargeted motion's time.

The human analysis (METHOD.md Chapter 2) gives, per trial with the device, the moment the lumbar
joint needs (``tauDyn_Nm``, inverse dynamics) and the part the person's own muscles give
(``tauJoint_Nm``, from EMG). Their ratio is what the person does not leave to the device. Where
the moment needed is small (the person upright, below `SMALL_MOMENT_SHARE` of its peak) the
ratio says nothing, and the person is taken to hold it alone (share 1): a device's share of
almost nothing is almost nothing. The retargeted motion runs ``time_scale`` times slower than
the person, from the recording's first frame.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError
from exobench.io.timeseries import read_timeseries_csv, write_timeseries_csv

FloatArray = NDArray[np.float64]

SMALL_MOMENT_SHARE = 0.15
"""Below this share of its peak the moment needed is too small for a ratio [-]."""


def own_share_profile(needed_Nm: FloatArray, own_Nm: FloatArray) -> FloatArray:
    """``clip(own / needed, 0, 1)``, and 1 where the moment needed is small [-]."""
    needed = np.asarray(needed_Nm, dtype=float)
    own = np.asarray(own_Nm, dtype=float)
    peak = float(np.max(np.abs(needed))) if needed.size else 0.0
    share = np.ones_like(needed)
    large = np.abs(needed) >= SMALL_MOMENT_SHARE * peak
    if peak > 0:
        share[large] = np.clip(own[large] / needed[large], 0.0, 1.0)
    return share


def write_own_share(path: Path, analysis_trial: Path, time_scale: float) -> FloatArray:
    """Write ``time_s, own_share`` for a retargeted trial from its human-analysis table.

    Args:
        path: The CSV to write.
        analysis_trial: ``exobench human analyze``'s ``trials/<name>.csv``.
        time_scale: How much slower the robot's motion is than the person's (the retargeting's
            ``time_scale``) [-].

    Returns:
        The share written, one value per row of the analysis table.

    Raises:
        DataFileError: If the table lacks ``time_s``, ``tauDyn_Nm`` or ``tauJoint_Nm``.
    """
    columns, values = read_timeseries_csv(analysis_trial)
    wanted = ("time_s", "tauDyn_Nm", "tauJoint_Nm")
    missing = [c for c in wanted if c not in columns]
    if missing:
        raise DataFileError(
            f"{analysis_trial} has no {', '.join(missing)} column",
            hint="give a trial table of exobench human analyze (a trial with the device)",
        )
    t, needed, own = (values[:, columns.index(c)] for c in wanted)
    share = own_share_profile(needed, own)
    write_timeseries_csv(
        path, ["time_s", "own_share"], np.column_stack([(t - t[0]) * time_scale, share])
    )
    return share
