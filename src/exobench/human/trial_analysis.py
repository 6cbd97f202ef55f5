"""`TrialAnalysis`: what the Chapter 2 analysis found in one trial."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from exobench.human.session import TrialConfig


@dataclass(frozen=True)
class TrialAnalysis:
    """What the analysis found in one trial.

    Attributes:
        config: The trial's entry in the session.
        times_s: (frames,) time [s].
        trunk_flexion_rad: (frames,) the trunk's forward inclination (pelvis tilt plus lumbar
            flexion), the thesis's "waist angle" [rad].
        tau_dyn_Nm: (frames,) L5/S1 extension moment, top-down [N·m].
        tau_dyn_bottom_up_Nm: (frames,) the same from the force plates, or None.
        activities: (frames x muscles) normalized activities.
        marker_rms_m: RMS marker error of the IK, or None when angles were read.
        gaps_filled: Marker gaps filled.
        gaps_left: Marker gaps too long to fill (left out of their frames' fit).
        emg_clipped: Channels found clipped.
    """

    config: TrialConfig
    times_s: NDArray[np.float64]
    trunk_flexion_rad: NDArray[np.float64]
    tau_dyn_Nm: NDArray[np.float64]
    tau_dyn_bottom_up_Nm: NDArray[np.float64] | None
    activities: NDArray[np.float64]
    marker_rms_m: float | None
    gaps_filled: int
    gaps_left: int
    emg_clipped: tuple[str, ...]
