"""Every recording in ../shared/data reads, in SI units; bad files raise DataFileError."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from exobench.errors import ChannelNotFoundError, DataFileError, MarkerGapError
from exobench.io.analog_data import AnalogData
from exobench.io.c3d import read_c3d, write_c3d
from exobench.io.emg_csv import read_emg_csv, write_emg_csv
from exobench.io.marker_data import MarkerData
from exobench.io.marker_gaps import fill_marker_gaps, find_marker_gaps, require_complete
from exobench.io.opensim_table import read_opensim_table, write_opensim_table
from exobench.io.resampling import resample_to_times, resample_uniform
from exobench.io.trc import read_trc, write_trc
from exobench.io.warnings import DataFileWarning


def test_tennis_serve_c3d(data_dir: Path) -> None:
    rec = read_c3d(data_dir / "kineticstoolkit/kinematics_tennis_serve.c3d")
    markers = rec.markers.without_prefix()
    assert markers.rate_hz == 50.0 and markers.n_frames == 1092 and len(markers.names) == 39
    assert "C7" in markers.names and not np.isnan(markers.positions_m).any()
    # Metres, z up: the head above the pelvis above the ankles, a person's height.
    assert (
        markers.marker("LFHD")[0, 2] > markers.marker("LASI")[0, 2] > markers.marker("LANK")[0, 2]
    )
    assert 1.4 < markers.marker("LFHD")[0, 2] < 2.0


def test_tennis_serve_with_gaps(data_dir: Path) -> None:
    full = read_c3d(data_dir / "kineticstoolkit/kinematics_tennis_serve.c3d").markers
    gappy = read_c3d(data_dir / "kineticstoolkit/kinematics_tennis_serve_nan.c3d").markers
    gaps = find_marker_gaps(gappy)
    assert gaps, "the _nan file has gaps"
    result = fill_marker_gaps(gappy, max_gap_s=0.1)
    assert len(result.filled) + len(result.unfilled) == len(gaps)
    # Filled samples are close to the complete recording (a spline over ≤ 0.1 s).
    for gap in result.filled:
        column = gappy.index(gap.marker)
        rows = slice(gap.first_frame, gap.first_frame + gap.n_frames)
        error = np.abs(result.markers.positions_m[rows, column] - full.positions_m[rows, column])
        assert error.max() < 0.05
    if result.unfilled:
        with pytest.raises(MarkerGapError, match="too long to fill"):
            require_complete(result, gappy.names)


def test_walk_c3d_force_plates_and_emg(data_dir: Path) -> None:
    rec = read_c3d(data_dir / "kineticstoolkit/walk.c3d")
    assert rec.markers.rate_hz == 100.0 and rec.markers.n_frames == 221
    assert rec.analogs.rate_hz == 2000.0
    assert len(rec.force_plates) == 4
    assert rec.model_outputs, "Plug-in Gait angles are model outputs, not markers"
    assert all(not name.endswith("Angles") for name in rec.markers.names)
    emg = rec.analogs.channel("Sensor 1.EMG1")
    assert rec.analogs.units[rec.analogs.index("Sensor 1.EMG1")] == "V"
    assert np.abs(emg).max() < 0.1  # volts, not millivolts
    loaded = [p for p in rec.force_plates if np.nanmax(p.force_N[:, 2]) > 100]
    assert loaded, "a foot lands on a plate"
    for plate in loaded:
        stance = plate.force_N[:, 2] > 50
        cop = plate.center_of_pressure_m[stance]
        low, high = plate.corners_m.min(axis=0), plate.corners_m.max(axis=0)
        assert np.all(cop[:, :2] > low[:2] - 0.02) and np.all(cop[:, :2] < high[:2] + 0.02)
        # A walker's vertical force peaks at about body weight (600–1200 N here).
        assert 500 < plate.force_N[:, 2].max() < 1500


def test_c3d_sample_and_pyomeca_c3d(data_dir: Path) -> None:
    sample = read_c3d(data_dir / "kineticstoolkit/c3d_sample.c3d")
    assert len(sample.markers.names) == 22 and len(sample.force_plates) == 6
    assert sample.analogs.rate_hz == 1000.0
    rf = sample.analogs.channel("Left Rectus femoris")
    assert sample.analogs.units[sample.analogs.index("Left Rectus femoris")] == "V"
    assert np.abs(rf).max() < 0.05  # recorded in mV, read in V
    box = read_c3d(data_dir / "pyomeca/markers_analogs.c3d")
    assert box.markers.n_frames == 580 and len(box.markers.names) == 51
    assert box.analogs.values.shape == (11600, 38)
    with pytest.raises(ChannelNotFoundError, match=r"Delt_ant\.EMG1"):
        box.analogs.channel("ES_right")


def test_trc_mot_sto_and_emg_csv(data_dir: Path) -> None:
    with pytest.warns(DataFileWarning, match="652"):
        trc = read_trc(data_dir / "pyomeca/markers.trc")
    assert len(trc.names) == 51 and trc.rate_hz == 100.0 and trc.declared_frames == 652
    assert 0.05 < np.nanmax(np.abs(trc.positions_m)) < 3.0  # mm read as m
    with pytest.warns(DataFileWarning):
        motion = read_opensim_table(data_dir / "pyomeca/inverse_kin.mot")
    assert motion.header["inDegrees"] == "yes"
    # Angles in radians, translations untouched.
    assert np.abs(motion.column("elbow_flexion")).max() < np.pi
    assert motion.column("thorax_tx")[0] == pytest.approx(-0.61262157)
    assert motion.column("elbow_flexion")[0] == pytest.approx(np.deg2rad(42.06628447))
    with pytest.warns(DataFileWarning):
        dynamics = read_opensim_table(data_dir / "pyomeca/inverse_dyn.sto")
    assert dynamics.column("thorax_ty_force")[0] == pytest.approx(215.9231827)
    emg = read_emg_csv(data_dir / "kineticstoolkit/emg_biceps_brachii.csv")
    assert emg.names == ("BicepsBrachiiR",) and 1800 < emg.rate_hz < 2100
    assert emg.n_samples == 6534


def test_round_trips(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    # Three markers a body apart, each moving a few millimetres per frame.
    positions = rng.normal(size=(1, 3, 3)) + np.cumsum(0.005 * rng.normal(size=(20, 3, 3)), axis=0)
    positions[4:6, 1] = np.nan
    markers = MarkerData(("A", "B", "C"), positions, 100.0)
    write_trc(tmp_path / "m.trc", markers)
    back = read_trc(tmp_path / "m.trc")
    np.testing.assert_allclose(back.positions_m, positions, atol=1e-8)
    analogs = AnalogData(("x", "y"), 1e-3 * rng.normal(size=(200, 2)), 1000.0, ("V", "V"))
    write_c3d(tmp_path / "m.c3d", markers, analogs)
    rec = read_c3d(tmp_path / "m.c3d")
    np.testing.assert_allclose(rec.markers.positions_m, positions, atol=1e-5)
    np.testing.assert_allclose(rec.analogs.values, analogs.values, atol=1e-6)
    write_emg_csv(tmp_path / "e.csv", analogs)
    np.testing.assert_allclose(read_emg_csv(tmp_path / "e.csv").values, analogs.values, rtol=1e-8)
    times = np.arange(10) * 0.01
    write_opensim_table(
        tmp_path / "q.mot",
        "Coordinates",
        ["a", "b_tx"],
        times,
        np.column_stack([np.linspace(0, 1, 10), np.ones(10)]),
        in_degrees=True,
    )
    table = read_opensim_table(tmp_path / "q.mot")
    np.testing.assert_allclose(table.column("a"), np.linspace(0, 1, 10), atol=1e-8)
    np.testing.assert_allclose(table.column("b_tx"), 1.0)


def test_bad_files(tmp_path: Path, data_dir: Path) -> None:
    cut = tmp_path / "cut.c3d"
    cut.write_bytes((data_dir / "pyomeca/markers_analogs.c3d").read_bytes()[:5000])
    with pytest.raises(DataFileError):
        read_c3d(cut)
    garbled = tmp_path / "garbled.c3d"
    garbled.write_bytes(b"not a c3d file at all" * 100)
    with pytest.raises(DataFileError, match="C3D"):
        read_c3d(garbled)
    lines = (data_dir / "pyomeca/markers.trc").read_text().splitlines()
    cut_trc = tmp_path / "cut.trc"
    cut_trc.write_text("\n".join([*lines[:20], lines[20][:40]]) + "\n")
    with pytest.raises(DataFileError, match="last row is cut"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        read_trc(cut_trc)
    with pytest.raises(DataFileError, match="not a TRC"):
        read_trc(garbled)
    mot = (data_dir / "pyomeca/inverse_kin.mot").read_text().splitlines()
    cut_mot = tmp_path / "cut.mot"
    cut_mot.write_text("\n".join([*mot[:30], mot[30][:50]]) + "\n")
    with pytest.raises(DataFileError, match="line 31"):
        read_opensim_table(cut_mot)
    with pytest.raises(DataFileError, match="does not exist"):
        read_emg_csv(tmp_path / "missing.csv")


def test_resampling() -> None:
    times = np.arange(0, 1, 0.001)
    signal = np.sin(2 * np.pi * 2 * times)
    new = np.arange(0.0, 0.99, 0.01)
    np.testing.assert_allclose(
        resample_to_times(times, signal, new), np.sin(2 * np.pi * 2 * new), atol=1e-4
    )
    down = resample_uniform(signal, 1000.0, 100.0)
    assert down.shape == (100,)
    np.testing.assert_allclose(down[10:-10], np.sin(2 * np.pi * 2 * times[::10])[10:-10], atol=1e-2)
    from exobench.errors import SignalError

    with pytest.raises(SignalError, match="covers"):
        resample_to_times(times, signal, np.array([0.5, 1.5]))
