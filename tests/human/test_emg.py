"""EMG processing against pyomeca on the same real recording, and the signal checks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from exobench.errors import ChannelNotFoundError, SignalError
from exobench.human.emg import check_clipping, filter_emg, integrate_emg, process_emg
from exobench.human.emg_settings import EmgSettings
from exobench.io.analog_data import AnalogData
from exobench.io.c3d import read_c3d

CHANNELS = ["Delt_ant.EMG1", "Delt_med.EMG2", "Biceps.EMG4", "Triceps.EMG5", "Trap_sup.EMG6"]


def test_against_pyomeca(data_dir: Path) -> None:
    pyomeca = pytest.importorskip("pyomeca")
    path = data_dir / "pyomeca/markers_analogs.c3d"
    theirs_raw = pyomeca.Analogs.from_c3d(str(path), usecols=CHANNELS)
    ours = read_c3d(path).analogs.select(CHANNELS)
    np.testing.assert_array_equal(ours.values, theirs_raw.values.T)
    settings = EmgSettings(filter_order=2)  # pyomeca's band_pass(order=2), same cut-offs
    band = theirs_raw.meca.band_pass(order=2, cutoff=[20, 400])
    filtered = filter_emg(ours.values, ours.rate_hz, settings)
    interior = slice(400, -400)  # the two libraries pad the ends differently
    scale = np.sqrt(np.mean(band.values.T[interior] ** 2, axis=0))
    error = np.sqrt(np.mean((filtered[interior] - band.values.T[interior]) ** 2, axis=0)) / scale
    assert error.max() < 1e-9
    window = round(0.1 * ours.rate_hz)
    their_envelope = band.meca.abs().rolling(time=window, center=True).mean().values.T
    our_envelope = integrate_emg(filtered, ours.rate_hz, settings)
    valid = ~np.isnan(their_envelope).any(axis=1)
    valid[:400] = valid[-400:] = False
    relative = np.abs(our_envelope[valid] - their_envelope[valid]).max(axis=0) / their_envelope[
        valid
    ].max(axis=0)
    assert relative.max() < 1e-9
    # Normalization by the maximum: pyomeca's normalize() gives percent of the maximum.
    theirs_percent = band.meca.abs().meca.normalize().values.T
    ours_unit = np.abs(filtered) / np.abs(filtered).max(axis=0)
    np.testing.assert_allclose(ours_unit[interior] * 100, theirs_percent[interior], atol=1e-6)


def test_rate_too_low_and_missing_channel() -> None:
    emg = AnalogData(("ES_right",), np.random.default_rng(0).normal(size=(2000, 1)), 600.0, ("V",))
    with pytest.raises(SignalError, match="cannot hold"):
        process_emg(emg, ["ES_right"], EmgSettings())
    with pytest.raises(ChannelNotFoundError, match="ES_right"):
        process_emg(emg, ["ES_left"], EmgSettings())


def test_clipping_detected() -> None:
    rng = np.random.default_rng(1)
    signal = rng.normal(size=20000) * 1e-3
    healthy = check_clipping(signal, 2000.0, "x", 0.001)
    assert not healthy.clipped
    clipped = check_clipping(np.clip(signal, -1e-3, 1e-3), 2000.0, "x", 0.001)
    assert clipped.clipped and clipped.clipped_fraction > 0.1


def test_envelope_of_known_amplitude() -> None:
    # Band-limited Gaussian noise of RMS σ: the mean rectified value is sqrt(2/π) σ_f, with σ_f
    # the RMS left after the filters, from their frequency response (what the synthetic truth
    # uses), here checked against the time-domain chain.
    from exobench.human.synthetic import band_limited_noise, filtered_noise_rms

    rng = np.random.default_rng(2)
    noise = band_limited_noise(rng, 40000, 2000.0, (60.0, 250.0)) * 2e-4
    hum = 1e-4 * np.sin(2 * np.pi * 50.0 * np.arange(40000) / 2000.0)
    emg = AnalogData(("m",), (noise + hum)[:, None], 2000.0, ("V",))
    envelope = process_emg(emg, ["m"], EmgSettings(powerline_hz=50.0)).values_V[2000:-2000, 0]
    passed = filtered_noise_rms(EmgSettings(powerline_hz=50.0), 2000.0, (60.0, 250.0))
    assert 0.9 < passed < 1.0
    assert envelope.mean() == pytest.approx(np.sqrt(2 / np.pi) * 2e-4 * passed, rel=0.01)


def test_powerline_fit_removes_drifting_hum_to_the_ends() -> None:
    # A 50.03 Hz hum whose amplitude drifts by a third along 6 s, on broadband noise: the fitted
    # hum leaves the band-passed noise as it was, ends included; a notch leaves hum at the ends.
    from exobench.human.emg import filter_emg
    from exobench.human.synthetic import band_limited_noise

    rate = 2000.0
    times = np.arange(12000) / rate
    noise = band_limited_noise(np.random.default_rng(5), times.size, rate, (30.0, 350.0)) * 2e-5
    hum = 1e-4 * (1 + times / 18.0) * np.sin(2 * np.pi * 50.03 * times + 0.7)
    hum += 1e-5 * np.sin(2 * np.pi * 150.09 * times)
    clean = filter_emg(noise, rate, EmgSettings())
    fitted = filter_emg(noise + hum, rate, EmgSettings(powerline_hz=50.0))
    notched = filter_emg(
        noise + hum, rate, EmgSettings(powerline_hz=50.0, powerline_removal="notch")
    )
    ends = np.r_[0:600, -600:0]
    left_fit = np.sqrt(np.mean((fitted - clean)[ends] ** 2))
    left_notch = np.sqrt(np.mean((notched - clean)[ends] ** 2))
    assert left_fit < 0.04 * 1e-4  # the noise's own projection on the fitted sinusoids: ~2 %
    assert left_notch > 4 * left_fit, left_notch
