"""Explicit resampling between the rates of different systems (EMG, mocap, force plates)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import interp1d
from scipy.signal import resample_poly

from exobench.errors import SignalError


def resample_to_times(
    times_s: NDArray[np.float64],
    values: NDArray[np.float64],
    new_times_s: NDArray[np.float64],
    kind: str = "linear",
) -> NDArray[np.float64]:
    """Interpolate samples onto other times (for signals already band-limited, e.g. envelopes).

    Args:
        times_s: (n,) increasing sample times [s].
        values: (n, ...) samples.
        new_times_s: (m,) times to interpolate at [s]; must lie inside `times_s`.
        kind: ``"linear"`` or ``"cubic"``.

    Raises:
        SignalError: Some new times lie outside the recorded span.
    """
    tolerance = 1e-9 + 1e-6 * float(np.median(np.diff(times_s)))
    if new_times_s[0] < times_s[0] - tolerance or new_times_s[-1] > times_s[-1] + tolerance:
        raise SignalError(
            f"cannot resample onto {new_times_s[0]:.3f}–{new_times_s[-1]:.3f} s: the signal "
            f"covers {times_s[0]:.3f}–{times_s[-1]:.3f} s",
            hint="cut both recordings to their common time span",
        )
    clipped = np.clip(new_times_s, times_s[0], times_s[-1])
    return np.asarray(interp1d(times_s, values, kind=kind, axis=0)(clipped))


def resample_uniform(
    values: NDArray[np.float64], rate_hz: float, new_rate_hz: float
) -> NDArray[np.float64]:
    """Change the rate of a uniformly sampled signal with an anti-aliasing polyphase filter.

    Args:
        values: (n, ...) samples along the first axis.
        rate_hz: Their rate [Hz].
        new_rate_hz: The rate wanted [Hz]; the ratio is approximated by a fraction with a
            denominator of at most 1000.
    """
    ratio = Fraction(new_rate_hz / rate_hz).limit_denominator(1000)
    return np.asarray(resample_poly(values, ratio.numerator, ratio.denominator, axis=0))
