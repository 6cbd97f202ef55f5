"""The user's strategy: how much of the lumbar torque the user still makes (Eqs. 2.4–2.6).

Without the device the muscles make all of it: `τ_dyn(t) ≈ Σ_i e_i(t) F_i l_i` (Eq. 2.5), and
the gains `F_i l_i` follow by least squares over the no-device trials (Eq. 2.6); gains are
forces times moment arms, so non-negative least squares is used (several trials and loads are
stacked). With the device, the same gains turn the EMG into the user's own torque `τ_joint`, and
the device's share is `τ_dyn − τ_joint` (Eq. 2.4). The thesis's figure of merit is the ratio
`τ_joint / max|τ_dyn|` over the supported window, as mean ± standard deviation; "Assumption 2"
(the user relaxes and lets the device carry the trunk) holds when that mean is small.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from exobench.errors import IdentificationError

# The thesis found 0.06 (5 kg) and 0.12 (10 kg) and called the user relaxed; 0.15 is above both
# and well below a user sharing the load with the device (0.5).
ASSUMPTION2_RATIO_THRESHOLD = 0.15


@dataclass(frozen=True)
class GainFit:
    """Gains identified from the no-device trials.

    Attributes:
        gains_Nm: (muscles,) `F_i l_i` per unit of normalized activity [N·m].
        r2: Coefficient of determination of the fit.
        rms_Nm: RMS of the fit's residual [N·m].
        n_samples: Samples used.
    """

    gains_Nm: NDArray[np.float64]
    r2: float
    rms_Nm: float
    n_samples: int


def identify_gains(
    activities: list[NDArray[np.float64]], torques_Nm: list[NDArray[np.float64]]
) -> GainFit:
    """Non-negative least squares of Eq. 2.6 over several trials.

    Args:
        activities: Per trial, (samples x muscles) normalized activities `e_i`.
        torques_Nm: Per trial, (samples,) lumbar moment `τ_dyn` [N·m].

    Raises:
        IdentificationError: No trial, mismatched lengths, or activities that cannot separate
            the muscles (rank deficient).
    """
    if not activities:
        raise IdentificationError(
            "no trial without the device to identify the EMG gains from",
            hint="add at least one trial with device: false to the session",
        )
    for e, tau in zip(activities, torques_Nm, strict=True):
        if e.shape[0] != tau.shape[0]:
            raise IdentificationError(
                f"a trial has {e.shape[0]} EMG samples but {tau.shape[0]} torque samples"
            )
    matrix = np.vstack(activities)
    target = np.concatenate(torques_Nm)
    if np.linalg.matrix_rank(matrix) < matrix.shape[1]:
        raise IdentificationError(
            "the muscles' activities are proportional: their gains cannot be told apart",
            hint="add trials with different left–right activity, or fit one combined channel",
        )
    gains, _ = nnls(matrix, target)
    residual = target - matrix @ gains
    total = float(np.sum((target - target.mean()) ** 2))
    r2 = 1.0 - float(residual @ residual) / total if total > 0 else float("nan")
    return GainFit(gains, r2, float(np.sqrt(np.mean(residual**2))), int(target.size))


def own_torque(
    gains_Nm: NDArray[np.float64], activities: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The user's own lumbar torque `τ_joint = Σ e_i F_i l_i` (Eq. 2.5) [N·m]."""
    return np.asarray(activities @ gains_Nm)


@dataclass(frozen=True)
class RatioStatistics:
    """`τ_joint / max|τ_dyn|` over the supported window, as the thesis reports it.

    Attributes:
        mean: Mean of the ratio.
        sd: Standard deviation of the ratio.
        window_s: (start, end) of the supported window [s].
        device_share_mean: Mean of `(τ_dyn − τ_joint) / max|τ_dyn|` over the window.
    """

    mean: float
    sd: float
    window_s: tuple[float, float]
    device_share_mean: float


def supported_window(
    times_s: NDArray[np.float64], trunk_flexion_rad: NDArray[np.float64], fraction: float = 0.2
) -> tuple[float, float]:
    """The span of the lift: from the first to the last frame bent by more than `fraction`.

    The thesis takes the ratio "from the start of the motion to the end of motion"; here the
    motion is where the trunk's flexion exceeds `fraction` of its range above the starting
    posture, which holds for squat and stoop lifts alike.
    """
    start = trunk_flexion_rad[0]
    excursion = trunk_flexion_rad - start
    span = float(np.max(excursion))
    if span <= 0:
        return float(times_s[0]), float(times_s[-1])
    inside = np.flatnonzero(excursion > fraction * span)
    return float(times_s[inside[0]]), float(times_s[inside[-1]])


def ratio_statistics(
    times_s: NDArray[np.float64],
    tau_dyn_Nm: NDArray[np.float64],
    tau_joint_Nm: NDArray[np.float64],
    window_s: tuple[float, float],
) -> RatioStatistics:
    """Mean and SD of `τ_joint / max|τ_dyn|` inside the window."""
    inside = (times_s >= window_s[0]) & (times_s <= window_s[1])
    peak = float(np.max(np.abs(tau_dyn_Nm)))
    if peak <= 0 or not inside.any():
        raise IdentificationError("the lumbar moment is zero or the supported window is empty")
    ratio = tau_joint_Nm[inside] / peak
    share = (tau_dyn_Nm[inside] - tau_joint_Nm[inside]) / peak
    return RatioStatistics(float(ratio.mean()), float(ratio.std()), window_s, float(share.mean()))
