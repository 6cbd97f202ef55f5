"""Force-plate recordings: the ground reaction in the laboratory frame, in SI units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class ForcePlateData:
    """One force plate.

    Attributes:
        force_N: (samples x 3) force the plate measures, laboratory frame [N].
        moment_Nm: (samples x 3) moment about the plate's origin, laboratory frame [N·m].
        center_of_pressure_m: (samples x 3) centre of pressure [m] (NaN while unloaded).
        free_moment_Nm: (samples x 3) free moment about the centre of pressure [N·m].
        corners_m: (4 x 3) plate corners [m].
        rate_hz: Sampling rate [Hz].
    """

    force_N: NDArray[np.float64]
    moment_Nm: NDArray[np.float64]
    center_of_pressure_m: NDArray[np.float64]
    free_moment_Nm: NDArray[np.float64]
    corners_m: NDArray[np.float64]
    rate_hz: float

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.force_N.shape[0])
