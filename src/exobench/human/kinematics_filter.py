"""Smoothing and differentiation of joint angles: what inverse dynamics needs from IK.

Joint angles are low-pass filtered by a zero-phase Butterworth filter (4th order, run forward and
backward; 6 Hz by default, Winter's choice for whole-body motion), then differentiated twice by
central differences (`numpy.gradient`, second order inside, first order at the ends).
Rotations of the pelvis are unwrapped first so a turn through ±180° does not look like a jump.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.signal import butter, sosfiltfilt

from exobench.errors import SignalError


@dataclass(frozen=True)
class JointKinematics:
    """Positions, velocities and accelerations of every coordinate.

    Attributes:
        times_s: (frames,) time [s].
        q: (frames x nq) positions [m, rad].
        v: (frames x nq) velocities [m/s, rad/s].
        a: (frames x nq) accelerations [m/s², rad/s²].
    """

    times_s: NDArray[np.float64]
    q: NDArray[np.float64]
    v: NDArray[np.float64]
    a: NDArray[np.float64]


def smooth_and_differentiate(
    times_s: NDArray[np.float64],
    q: NDArray[np.float64],
    cutoff_hz: float | None = 6.0,
    order: int = 4,
) -> JointKinematics:
    """Low-pass the angles and differentiate them.

    Args:
        times_s: (frames,) uniformly spaced times [s].
        q: (frames x nq) positions.
        cutoff_hz: Low-pass cut-off [Hz]; None skips the filter (for noise-free angles).
        order: Butterworth order (the forward-backward pass doubles it).

    Raises:
        SignalError: Too few frames, or a cut-off at or above the Nyquist frequency.
    """
    if len(times_s) < 5:
        raise SignalError(f"{len(times_s)} frames are too few to differentiate")
    step = float(np.median(np.diff(times_s)))
    rate = 1.0 / step
    q = np.unwrap(np.asarray(q, dtype=float), axis=0, period=2 * np.pi)
    if cutoff_hz is not None:
        if cutoff_hz >= rate / 2:
            raise SignalError(
                f"a {cutoff_hz:g} Hz low-pass is impossible at {rate:g} Hz",
                hint="lower the cut-off below half the frame rate",
            )
        sos = butter(order, cutoff_hz, fs=rate, output="sos")
        q = sosfiltfilt(sos, q, axis=0)
    v = np.gradient(q, step, axis=0)
    a = np.gradient(v, step, axis=0)
    return JointKinematics(np.asarray(times_s), q, v, a)
