"""EMG to muscle activity: band-pass, notch, rectify, integrate, normalize (Eq. 2.5 text).

The chain follows the thesis: band-pass 20–400 Hz, full-wave rectification, integration over a
100 ms window (IEMG), normalization by the maximum so that `e_i ∈ [0, 1]`. The IEMG here is the
window's mean rectified value [V] (the integral divided by the window): the same shape, in
volts, so that a rest level can be subtracted and the normalization constant keeps a unit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import uniform_filter1d
from scipy.signal import butter, iirnotch, sosfiltfilt, tf2sos

from exobench.errors import SignalError
from exobench.human.emg_settings import EmgSettings
from exobench.human.powerline import remove_powerline_hum
from exobench.io.analog_data import AnalogData
from exobench.io.resampling import resample_to_times


@dataclass(frozen=True)
class EmgQuality:
    """Signal checks of one channel.

    Attributes:
        channel: The channel's name.
        clipped_fraction: Fraction of samples at the channel's extreme value (within 0.5 %).
        longest_flat_s: Longest run of identical consecutive samples [s] (a saturated or dead
            amplifier).
        clipped: Whether `clipped_fraction` exceeds the settings' limit or a flat run at the
            extreme lasts longer than 5 ms.
    """

    channel: str
    clipped_fraction: float
    longest_flat_s: float
    clipped: bool


@dataclass(frozen=True)
class EmgEnvelope:
    """IEMG of several channels (not yet normalized).

    Attributes:
        names: Channel names.
        times_s: (samples,) time [s].
        values_V: (samples x channels) mean rectified value over the window [V].
        quality: The checks of each raw channel.
    """

    names: tuple[str, ...]
    times_s: NDArray[np.float64]
    values_V: NDArray[np.float64]
    quality: tuple[EmgQuality, ...]


def band_pass_sos(settings: EmgSettings, rate_hz: float) -> NDArray[np.float64]:
    """Second-order sections of the Butterworth band-pass.

    Raises:
        SignalError: The rate cannot carry the band (the upper cut-off must be below Nyquist).
    """
    nyquist = rate_hz / 2.0
    if settings.band_high_hz >= nyquist:
        raise SignalError(
            f"EMG sampled at {rate_hz:g} Hz cannot hold a {settings.band_low_hz:g}–"
            f"{settings.band_high_hz:g} Hz band (Nyquist {nyquist:g} Hz)",
            hint=f"record EMG above {2 * settings.band_high_hz:g} Hz or lower band_high_hz",
        )
    return np.asarray(
        butter(
            settings.filter_order,
            [settings.band_low_hz, settings.band_high_hz],
            btype="bandpass",
            fs=rate_hz,
            output="sos",
        )
    )


def check_clipping(
    signal: NDArray[np.float64], rate_hz: float, name: str, limit: float
) -> EmgQuality:
    """Detect clipping and saturation in one raw channel.

    A clipped amplifier piles samples at its rails: the fraction of samples within 0.5 % of the
    channel's largest magnitude is near 1/n for a healthy signal and large for a clipped one.
    A saturated or disconnected channel repeats one value: the longest run of equal samples.
    """
    magnitude = np.abs(signal)
    peak = float(magnitude.max()) if signal.size else 0.0
    at_rail = magnitude >= 0.995 * peak if peak > 0 else np.ones(signal.shape, dtype=bool)
    fraction = float(at_rail.mean()) if signal.size else 0.0
    same = np.concatenate([[False], np.diff(signal) == 0, [False]])
    edges = np.flatnonzero(np.diff(same.astype(int)))
    runs = edges[1::2] - edges[::2]
    longest = (int(runs.max()) + 1) / rate_hz if runs.size else 1.0 / rate_hz
    flat_at_rail = False
    if runs.size:
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            if (stop - start + 1) / rate_hz > 0.005 and at_rail[start]:
                flat_at_rail = True
                break
    return EmgQuality(name, fraction, longest, fraction > limit or flat_at_rail)


def filter_sos(settings: EmgSettings, rate_hz: float) -> NDArray[np.float64]:
    """The linear filter chain as second-order sections.

    The band-pass, then the notches when the hum is removed by notch filters (a fitted hum is
    not a filter and is not included).
    """
    sos = band_pass_sos(settings, rate_hz)
    if settings.powerline_hz is not None and settings.powerline_removal == "notch":
        for harmonic in range(1, settings.powerline_harmonics + 1):
            frequency = settings.powerline_hz * harmonic
            if frequency >= rate_hz / 2.0:
                break
            b, a = iirnotch(frequency, settings.notch_quality, fs=rate_hz)
            sos = np.vstack([sos, tf2sos(b, a)])
    return sos


def filter_emg(
    signal: NDArray[np.float64], rate_hz: float, settings: EmgSettings
) -> NDArray[np.float64]:
    """Remove the powerline hum (when set) and band-pass raw EMG, zero phase.

    The hum is fitted before the band-pass: a sinusoid cut off at the record's ends makes the
    band-pass ring there too.

    Args:
        signal: (samples,) or (samples x channels) raw EMG [V].
        rate_hz: Its rate [Hz].
        settings: The processing settings.
    """
    centered = signal - np.mean(signal, axis=0)
    if settings.powerline_hz is not None and settings.powerline_removal == "fit":
        centered = remove_powerline_hum(
            centered,
            rate_hz,
            settings.powerline_hz,
            settings.powerline_harmonics,
            settings.powerline_block_s,
        )
    return np.asarray(sosfiltfilt(filter_sos(settings, rate_hz), centered, axis=0))


def integrate_emg(
    filtered: NDArray[np.float64], rate_hz: float, settings: EmgSettings
) -> NDArray[np.float64]:
    """Full-wave rectify and average over a centred window (the IEMG per window) [V]."""
    width = max(1, round(settings.window_s * rate_hz))
    return np.asarray(uniform_filter1d(np.abs(filtered), size=width, axis=0, mode="nearest"))


def process_emg(
    emg: AnalogData, channels: list[str] | tuple[str, ...], settings: EmgSettings
) -> EmgEnvelope:
    """Raw EMG channels to their IEMG envelopes [V].

    Args:
        emg: The recording.
        channels: The channels to process (a missing one raises, listing those present).
        settings: The processing settings.

    Raises:
        ChannelNotFoundError: A channel is not in the recording.
        SignalError: The rate cannot carry the band, or the recording is shorter than the
            integration window.
    """
    selected = emg.select(list(channels))
    if settings.powerline_hz is not None and settings.powerline_hz >= emg.rate_hz / 2.0:
        raise SignalError(
            f"powerline_hz {settings.powerline_hz:g} Hz is above the Nyquist frequency of EMG "
            f"sampled at {emg.rate_hz:g} Hz",
            hint="set emg.settings.powerline_hz to the mains frequency (50 or 60 Hz)",
        )
    if selected.n_samples < 3 * max(1, round(settings.window_s * emg.rate_hz)):
        raise SignalError(
            f"EMG of {selected.n_samples} samples is too short for a "
            f"{settings.window_s:g} s window",
            hint="check the EMG file",
        )
    quality = tuple(
        check_clipping(selected.values[:, i], emg.rate_hz, name, settings.clip_fraction_limit)
        for i, name in enumerate(selected.names)
    )
    filtered = filter_emg(selected.values, emg.rate_hz, settings)
    envelope = integrate_emg(filtered, emg.rate_hz, settings)
    return EmgEnvelope(selected.names, selected.times_s, envelope, quality)


def remove_noise_floor(
    envelope: NDArray[np.float64], floor_V: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Subtract a rest level in quadrature: `sqrt(max(e² − floor², 0))`.

    The mean rectified value of activity plus independent noise grows as the root of the sum of
    their powers, so the noise floor is removed in quadrature, not by subtraction.
    """
    return np.sqrt(np.maximum(envelope**2 - np.asarray(floor_V) ** 2, 0.0))


def envelope_at(
    envelope: EmgEnvelope, times_s: NDArray[np.float64], values: NDArray[np.float64] | None = None
) -> NDArray[np.float64]:
    """The envelope (or `values` on its time base) interpolated at the motion's frame times.

    The envelope is already low-pass (the window averages over 100 ms), so linear interpolation
    onto the slower motion rate does not alias.
    """
    data = envelope.values_V if values is None else values
    return resample_to_times(envelope.times_s, data, times_s)
