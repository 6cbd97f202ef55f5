"""Headers checked against data: units, rates, angle units, truncation (issue 14, classes 2–3)."""

import numpy as np
import pytest

from exobench.errors import DataFileError
from exobench.io.c3d import read_c3d, write_c3d
from exobench.io.marker_data import MarkerData
from exobench.io.opensim_table import read_motion, read_opensim_table, write_opensim_table
from exobench.io.trc import read_trc, write_trc


def _body(frames=200, rate=100.0):
    """Ten markers on a 1.7 m body, swaying."""
    rng = np.random.default_rng(1)
    base = rng.uniform([-0.2, -0.2, 0.0], [0.2, 0.2, 1.7], size=(10, 3))
    sway = 0.05 * np.sin(np.linspace(0, 4, frames))[:, None, None]
    return MarkerData(tuple(f"M{i}" for i in range(10)), base[None] + sway, rate)


def _edit(path, old, new, count=1):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, count))


def test_a_good_trc_reads(tmp_path):
    write_trc(tmp_path / "ok.trc", _body())
    assert read_trc(tmp_path / "ok.trc").positions_m.shape == (200, 10, 3)


def test_millimetres_labelled_metres_are_refused_and_the_unit_named(tmp_path):
    path = tmp_path / "mm_as_m.trc"
    write_trc(path, _body())
    _edit(path, "\tmm\t", "\tm\t")
    with pytest.raises(DataFileError, match=r"mm_as_m\.trc.*spread over .* m, no body's") as err:
        read_trc(path)
    assert "millimetres" in err.value.hint


def test_metres_labelled_millimetres_are_refused(tmp_path):
    body = _body()
    path = tmp_path / "m_as_mm.trc"
    write_trc(path, MarkerData(body.names, body.positions_m / 1000.0, body.rate_hz))
    with pytest.raises(DataFileError, match="no body's size") as err:
        read_trc(path)
    assert "metres" in err.value.hint


def test_an_unknown_unit_is_refused(tmp_path):
    path = tmp_path / "furlong.trc"
    write_trc(path, _body())
    _edit(path, "\tmm\t", "\tfurlong\t")
    with pytest.raises(DataFileError, match="'furlong' is not a length unit"):
        read_trc(path)


def test_a_rate_that_contradicts_the_time_column_is_refused(tmp_path):
    path = tmp_path / "rate.trc"
    write_trc(path, _body())
    _edit(path, "100\t100\t200", "250\t250\t200")
    with pytest.raises(DataFileError, match="250 Hz but the time column steps at 100 Hz"):
        read_trc(path)


def test_an_infinite_cell_and_time_going_back_are_refused(tmp_path):
    path = tmp_path / "inf.trc"
    write_trc(path, _body())
    lines = path.read_text().splitlines()
    cells = lines[10].split("\t")
    cells[4] = "inf"
    lines[10] = "\t".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DataFileError, match="infinite value at sample 5"):
        read_trc(path)
    back = tmp_path / "back.trc"
    write_trc(back, _body())
    lines = back.read_text().splitlines()
    lines[20], lines[21] = lines[21], lines[20]
    back.write_text("\n".join(lines) + "\n")
    with pytest.raises(DataFileError, match="time does not increase"):
        read_trc(back)


def test_degrees_in_a_motion_that_says_radians_are_refused(tmp_path):
    times = np.arange(100) / 100.0
    angles = np.column_stack([40.0 * np.sin(times), 10.0 * times])  # degrees
    path = tmp_path / "ik.mot"
    write_opensim_table(path, "ik", ["hip_flexion_r", "pelvis_tx"], times, angles, in_degrees=False)
    with pytest.raises(DataFileError, match=r"'hip_flexion_r' reaches .* past a full turn") as err:
        read_motion(path)
    assert "inDegrees=yes" in err.value.hint
    write_opensim_table(path, "ik", ["hip_flexion_r", "pelvis_tx"], times, np.deg2rad(angles))
    assert read_motion(path).values.shape == (100, 2)
    _edit(path, "inDegrees=no", "inDegrees=maybe")
    with pytest.raises(DataFileError, match="inDegrees=maybe is neither"):
        read_opensim_table(path)


def test_a_truncated_c3d_is_refused_with_its_name(tmp_path):
    path = tmp_path / "whole.c3d"
    write_c3d(path, _body(frames=500))
    assert read_c3d(path).markers.positions_m.shape[0] == 500
    data = path.read_bytes()
    half = tmp_path / "half.c3d"
    half.write_bytes(data[: len(data) // 2])
    with pytest.raises(DataFileError, match=r"half\.c3d") as err:
        read_c3d(half)
    assert "truncated" in str(err.value) + (err.value.hint or "")


def test_a_c3d_with_garbled_data_bytes_is_refused(tmp_path):
    path = tmp_path / "whole.c3d"
    write_c3d(path, _body(frames=300))
    data = bytearray(path.read_bytes())
    # Byte-swap the last quarter of the point data: float32s become huge or tiny nonsense.
    start = len(data) * 3 // 4
    for i in range(start, len(data) - 4, 4):
        data[i : i + 4] = data[i : i + 4][::-1]
    garbled = tmp_path / "garbled.c3d"
    garbled.write_bytes(bytes(data))
    with pytest.raises(DataFileError, match=r"garbled\.c3d"):
        read_c3d(garbled)


def test_emg_in_an_unknown_unit_or_with_gaps_or_in_millivolts_read_as_volts(tmp_path):
    from exobench.io.emg_csv import read_emg_csv

    times = np.arange(200) / 1000.0
    signal = 1e-4 * np.sin(2 * np.pi * 50 * times)

    def write(name, header, values):
        path = tmp_path / name
        rows = "\n".join(f"{t:.6f},{v}" for t, v in zip(times, values, strict=True))
        path.write_text(f"time,{header}\n{rows}\n")
        return path

    assert read_emg_csv(write("ok.csv", "ES [mV]", 1000 * signal)).values.max() < 1e-3
    with pytest.raises(DataFileError, match="'ES' is in 'furlong', not a voltage"):
        read_emg_csv(write("unit.csv", "ES [furlong]", signal))
    gap = [str(v) for v in signal]
    gap[57] = "nan"
    with pytest.raises(DataFileError, match="row 59, column 'ES' is nan"):
        read_emg_csv(write("gap.csv", "ES", gap))
    with pytest.raises(DataFileError, match="reaches 5 V, beyond any surface EMG") as err:
        read_emg_csv(write("mv.csv", "ES", 5.0 * np.sign(signal + 1e-12)))
    assert "mV" in err.value.hint


def test_a_folder_or_a_pipe_is_named_as_such_not_as_missing(tmp_path):
    import os

    with pytest.raises(DataFileError, match="is a folder, not a file"):
        read_trc(tmp_path)
    pipe = tmp_path / "pipe.trc"
    os.mkfifo(pipe)
    with pytest.raises(DataFileError, match="not a regular file"):
        read_trc(pipe)
    with pytest.raises(DataFileError, match="does not exist"):
        read_c3d(tmp_path / "missing.c3d")


def test_a_gap_in_a_motion_is_named(tmp_path):
    times = np.arange(50) / 100.0
    values = np.column_stack([0.1 * times, times])
    values[17, 0] = np.nan
    path = tmp_path / "gap.mot"
    write_opensim_table(path, "ik", ["hip_flexion_r", "pelvis_tx"], times, values)
    with pytest.raises(DataFileError, match="'hip_flexion_r' is NaN at row 18"):
        read_motion(path)


def test_a_marker_leaping_faster_than_a_body_is_refused_a_fast_hand_is_not(tmp_path):
    from exobench.io.plausibility import MARKER_SPEED_MAX_M_PER_S, check_marker_speed

    body = _body()
    # A hand at 30 m/s (faster than a pitcher's) passes; one frame 1 m off does not.
    fast = body.positions_m.copy()
    fast[:, 3, 0] += 30.0 * np.arange(body.n_frames) / body.rate_hz
    check_marker_speed(tmp_path / "f.trc", body.names, fast, body.rate_hz)
    corrupt = body.positions_m.copy()
    corrupt[57, 4] += [1.0, 0.0, 0.0]
    with pytest.raises(DataFileError, match=r"'M4' leaps 1 m between frames 57 and 58"):
        check_marker_speed(tmp_path / "c.trc", body.names, corrupt, body.rate_hz)
    assert MARKER_SPEED_MAX_M_PER_S > 30.0


def test_time_that_jumps_is_missing_frames(tmp_path):
    from exobench.io.plausibility import check_time_column

    times = np.arange(100) * 0.01
    check_time_column(tmp_path / "a.trc", times, 100.0, "DataRate")
    with pytest.raises(DataFileError, match=r"time jumps from 0.49 s to 0.8 s after sample 50"):
        check_time_column(tmp_path / "a.trc", np.delete(times, range(50, 80)), 100.0)
    with pytest.raises(DataFileError, match="DataRate 0 Hz is not a sampling rate"):
        check_time_column(tmp_path / "a.trc", times, 0.0, "DataRate")


def test_more_frames_than_declared_is_an_error_fewer_a_warning(tmp_path):
    from exobench.io.warnings import DataFileWarning

    path = tmp_path / "m.trc"
    write_trc(path, _body())
    _edit(path, "\t200\t10\t", "\t150\t10\t")
    with pytest.raises(DataFileError, match="NumFrames is 150 but the file holds 200"):
        read_trc(path)
    _edit(path, "\t150\t10\t", "\t250\t10\t")
    with pytest.warns(DataFileWarning, match="declares 250 frames, the file holds 200"):
        read_trc(path)


def test_a_marker_named_twice_is_refused(tmp_path):
    path = tmp_path / "m.trc"
    write_trc(path, _body())
    _edit(path, "\tM3\t", "\tM2\t")
    with pytest.raises(DataFileError, match="marker M2 is named twice"):
        read_trc(path)


def test_garbled_c3d_labels_are_refused(tmp_path):
    from exobench.io.c3d import check_labels

    check_labels(tmp_path / "a.c3d", ["LASI", "Derrick:RFIN", "épaule"], "point")
    with pytest.raises(DataFileError, match="label 'RT¶½' is garbled"):
        check_labels(tmp_path / "a.c3d", ["LASI", "RT\xb6\xbd"], "point")


def test_table_counts_are_checked_against_the_table(tmp_path):
    path = tmp_path / "q.mot"
    times = np.arange(10) * 0.01
    write_opensim_table(path, "Coordinates", ["a"], times, np.zeros((10, 1)), in_degrees=False)
    _edit(path, "nColumns=2", "nColumns=3")
    with pytest.raises(DataFileError, match="nColumns is 3 but the table has 2 columns"):
        read_opensim_table(path)
    _edit(path, "nColumns=3", "nColumns=2")
    _edit(path, "nRows=10", "nRows=4")
    with pytest.raises(DataFileError, match="nRows is 4 but the file holds 10 rows"):
        read_opensim_table(path)
