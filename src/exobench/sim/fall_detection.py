"""Deciding from ground truth whether the robot fell (the cross-check of `SensorFallDetector`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.robot.interface import FallVerdict
from exobench.sim.ground_truth import TRUTH_COLUMNS

__all__ = ["FallVerdict", "detect_fall"]


def detect_fall(
    truth: NDArray[np.float64], max_drop_m: float = 0.25, max_tilt_rad: float = 0.6
) -> FallVerdict:
    """Check a ground-truth log for a fall.

    A fall is the base dropping more than ``max_drop_m`` below its initial height or its z axis
    tilting more than ``max_tilt_rad`` beyond its tilt from vertical at the start (a recorded
    lift may start with the pelvis pitched forward by half a radian; standing, that is 0).

    Args:
        truth: Rows of `TRUTH_COLUMNS`.
        max_drop_m: Allowed drop of the base [m].
        max_tilt_rad: Allowed tilt of the base beyond its tilt at the start [rad].

    Returns:
        The verdict.
    """
    if truth.shape[0] == 0:
        return FallVerdict(False)
    col = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
    z = truth[:, col["base_z_m"]]
    qx, qy = truth[:, col["base_qx"]], truth[:, col["base_qy"]]
    # The base z axis' vertical component is 1 − 2(qx² + qy²) for a unit quaternion.
    tilt = np.arccos(np.clip(1.0 - 2.0 * (qx**2 + qy**2), -1.0, 1.0))
    dropped = z < z[0] - max_drop_m
    tilted = tilt > tilt[0] + max_tilt_rad
    bad = np.flatnonzero(dropped | tilted)
    if bad.size == 0:
        return FallVerdict(False)
    i = int(bad[0])
    reason = f"base dropped {z[0] - z[i]:.2f} m" if dropped[i] else f"base tilted {tilt[i]:.2f} rad"
    return FallVerdict(True, float(truth[i, col["time_s"]]), reason)
