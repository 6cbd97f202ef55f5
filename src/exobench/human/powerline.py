"""Powerline hum removed by fitting sinusoids (no filter ringing at the ends of a trial).

An IIR notch of quality `Q` at `f` rings for about `Q / (π f)` (0.19 s at 50 Hz, Q = 30), and a
zero-phase pass doubles that: the first and last half second of a 5 s lifting trial keep part of
the hum, which rectification turns into a false activity. Fitting the hum instead (a sinusoid
per harmonic, its frequency refined around the nominal one and its amplitude and phase allowed
to change linearly, in overlapping blocks so that a slowly drifting hum is followed) removes it
evenly to the ends: the idea of EEGLAB's CleanLine, without its multitaper. The fit takes out of
a broadband EMG only its projection on four basis signals per block, a fraction `√(4 / n)` of
the EMG's power near the mains frequency: nothing measurable in an envelope.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

FREQUENCY_SEARCH_HZ = 0.5
"""How far from the nominal frequency (per harmonic) the fitted frequency may lie [Hz]."""


def _fit_sinusoid(
    times_s: NDArray[np.float64], signal: NDArray[np.float64], frequency_hz: float
) -> tuple[float, NDArray[np.float64]]:
    """Least-squares sinusoid at one frequency with a linearly changing amplitude and phase.

    Returns:
        The fitted component's RMS [V] and its samples [V].
    """
    phase = 2.0 * np.pi * frequency_hz * times_s
    ramp = (times_s - times_s.mean()) / max(float(np.ptp(times_s)), 1e-12)
    basis = np.column_stack(
        [np.cos(phase), np.sin(phase), ramp * np.cos(phase), ramp * np.sin(phase)]
    )
    coefficients, *_ = np.linalg.lstsq(basis, signal, rcond=None)
    fitted = basis @ coefficients
    return float(np.sqrt(np.mean(fitted**2))), fitted


def fit_hum(
    times_s: NDArray[np.float64], signal: NDArray[np.float64], frequency_hz: float
) -> NDArray[np.float64]:
    """The component near `frequency_hz` that best fits `signal` (frequency refined) [V].

    Args:
        times_s: (samples,) time [s].
        signal: (samples,) one channel [V].
        frequency_hz: Nominal frequency of the hum component [Hz].
    """
    search = minimize_scalar(
        lambda f: -_fit_sinusoid(times_s, signal, f)[0],
        bounds=(frequency_hz - FREQUENCY_SEARCH_HZ, frequency_hz + FREQUENCY_SEARCH_HZ),
        method="bounded",
        options={"xatol": 1e-4},
    )
    return _fit_sinusoid(times_s, signal, float(search.x))[1]


def remove_powerline_hum(
    signal: NDArray[np.float64],
    rate_hz: float,
    powerline_hz: float,
    harmonics: int,
    block_s: float = 2.0,
) -> NDArray[np.float64]:
    """Subtract the fitted hum and its harmonics from every channel.

    The record is cut into blocks of `block_s` overlapping by half; each block's fitted hum is
    weighted by a Hann window and the weighted fits are averaged, so that the hum may drift
    slowly in amplitude and phase along the record.

    Args:
        signal: (samples,) or (samples x channels) EMG [V].
        rate_hz: Its rate [Hz].
        powerline_hz: Mains frequency (50 or 60) [Hz].
        harmonics: How many harmonics (the fundamental is the first) below Nyquist to remove.
        block_s: Length of a block [s].

    Returns:
        The signal without the hum, same shape.
    """
    data = np.asarray(signal, dtype=float)
    columns = data.reshape(data.shape[0], -1).copy()
    samples = columns.shape[0]
    block = min(samples, max(8, round(block_s * rate_hz)))
    step = max(1, block // 2)
    starts = list(range(0, max(1, samples - block + 1), step))
    if starts[-1] + block < samples:
        starts.append(samples - block)
    weight = np.hanning(block + 2)[1:-1]
    times = np.arange(samples) / rate_hz
    frequencies = [
        powerline_hz * h for h in range(1, harmonics + 1) if powerline_hz * h < rate_hz / 2.0
    ]
    for frequency in frequencies:
        hum = np.zeros_like(columns)
        total = np.zeros(samples)
        for start in starts:
            part = slice(start, start + block)
            for c in range(columns.shape[1]):
                hum[part, c] += weight * fit_hum(times[part], columns[part, c], frequency)
            total[part] += weight
        columns -= hum / total[:, None]
    return columns.reshape(data.shape)
