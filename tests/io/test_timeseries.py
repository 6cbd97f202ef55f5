"""`write_timeseries_csv` writes what ``np.savetxt`` wrote, byte for byte, and reads back."""

from __future__ import annotations

import numpy as np

from exobench.io.timeseries import read_timeseries_csv, write_timeseries_csv


def test_the_table_is_savetxts_bytes_and_reads_back(tmp_path):
    rng = np.random.default_rng(3)
    values = rng.normal(size=(257, 9)) * 10.0 ** rng.integers(-12, 9, size=(257, 9))
    values[::5, 2] = 0.0
    values[7, 1] = -0.0
    values[3, 4] = np.nan
    values[4, 4] = np.inf
    values[:, 0] = np.arange(257) * 0.001
    columns = [f"c{i}_N" for i in range(9)]
    written = tmp_path / "table.csv"
    write_timeseries_csv(written, columns, values)
    expected = tmp_path / "savetxt.csv"
    np.savetxt(expected, values, delimiter=",", header=",".join(columns), comments="", fmt="%.9g")
    assert written.read_bytes() == expected.read_bytes()
    names, back = read_timeseries_csv(written)
    assert names == columns
    np.testing.assert_allclose(back, values, rtol=1e-8, atol=0.0, equal_nan=True)


def test_an_empty_table_is_its_header(tmp_path):
    path = tmp_path / "empty.csv"
    write_timeseries_csv(path, ["time_s", "x_m"], np.zeros((0, 2)))
    assert path.read_text(encoding="utf-8") == "time_s,x_m\n"
