"""`exobench human synth` and `exobench human analyze`, and their errors on bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from exobench.cli import main


@pytest.fixture(scope="module")
def session(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("cli") / "S"
    assert main(["human", "synth", "--out", str(root), "--quiet"]) == 0
    return root


def test_analyze_writes_summary_and_plots(session: Path, tmp_path: Path) -> None:
    out = tmp_path / "D"
    assert (
        main(["human", "analyze", str(session / "session.yaml"), "--out", str(out), "--quiet"]) == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    for key in (
        "gains",
        "gains_truth",
        "fit_r2",
        "own_torque_rms_error_pct",
        "assumption2_holds",
        "assumption2_threshold",
    ):
        assert key in summary
    for group in summary["per_load"].values():
        assert {"ratio_mean", "ratio_sd"} <= set(group)
    assert (out / "ratio_table.csv").read_text().startswith("load_kg,ratio_mean")
    figures = {f.name for f in (out / "figures").glob("*.png")}
    assert {"load_5kg.png", "load_10kg.png"} <= figures
    assert len(figures) == 8 + 2  # one per trial, one per load (Figs. 2.7–2.8)


def _edited(session: Path, tmp_path: Path, edit) -> Path:
    data = yaml.safe_load((session / "session.yaml").read_text())
    edit(data)
    for item in session.iterdir():
        target = tmp_path / item.name
        if not target.exists():
            target.symlink_to(item)
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_missing_load_mass(session: Path, tmp_path: Path, capsys) -> None:
    path = _edited(session, tmp_path, lambda d: d["trials"][0].pop("load_kg"))
    out = tmp_path / "D"
    assert main(["human", "analyze", str(path), "--out", str(out), "--quiet"]) == 2
    assert "load_kg" in capsys.readouterr().err
    assert not out.exists()


def test_missing_emg_channel_lists_present(session: Path, tmp_path: Path, capsys) -> None:
    path = _edited(session, tmp_path, lambda d: d["emg"].update(channels=["ES_right", "MF_left"]))
    out = tmp_path / "D"
    assert main(["human", "analyze", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "MF_left" in err and "ES_left" in err and err.count("\n") == 1
    assert not out.exists()


def test_garbled_markers(session: Path, tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.trc"
    bad.write_text("garbage\n" * 10)
    path = _edited(session, tmp_path, lambda d: d["trials"][0].update(markers="bad.trc"))
    assert main(["human", "analyze", str(path), "--out", str(tmp_path / "D"), "--quiet"]) == 2
    assert "not a TRC" in capsys.readouterr().err


def test_c3d_with_gaps_as_emg_source_reports_channels(
    data_dir: Path, session: Path, tmp_path: Path, capsys
) -> None:
    gappy = data_dir / "kineticstoolkit/kinematics_tennis_serve_nan.c3d"
    path = _edited(session, tmp_path, lambda d: d["trials"][0].update(emg=str(gappy)))
    assert main(["human", "analyze", str(path), "--out", str(tmp_path / "D"), "--quiet"]) == 2
    assert "ES_right" in capsys.readouterr().err


def test_opensim_backend_without_opensim(session: Path, tmp_path: Path, monkeypatch, capsys):
    # An `opensim:` section where the extra is not installed: one line naming the fix, exit 2,
    # no output folder.
    import sys

    monkeypatch.setitem(sys.modules, "opensim", None)
    path = _edited(session, tmp_path, lambda d: d.update(opensim={}))
    out = tmp_path / "D"
    assert main(["human", "analyze", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "OpenSim is not installed" in err[0] and "[opensim]" in err[0]
    assert not out.exists()


def test_clipped_emg_stops_the_analysis_unless_downgraded(session: Path, tmp_path: Path, capsys):
    import numpy as np

    data = yaml.safe_load((session / "session.yaml").read_text())
    trial = data["trials"][0]
    source = session / trial["emg"]
    lines = source.read_text().splitlines()
    header, rows = lines[0], [line.split(",") for line in lines[1:]]
    values = np.array([[float(c) for c in row] for row in rows])
    rail = 0.3 * np.abs(values[:, 1]).max()
    values[:, 1] = np.clip(values[:, 1], -rail, rail)  # the amplifier saturates
    clipped = tmp_path / "clipped_emg.csv"
    clipped.write_text(header + "\n" + "\n".join(",".join(f"{v:.9g}" for v in r) for r in values))
    path = _edited(session, tmp_path, lambda d: d["trials"][0].update(emg="clipped_emg.csv"))
    out = tmp_path / "D"
    assert main(["human", "analyze", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "EMG clipped, saturated or dead" in err and trial["name"] in err and err.count("\n") == 1
    assert not out.exists()
    (tmp_path / "warn").mkdir()
    warned = _edited(
        session,
        tmp_path / "warn",
        lambda d: (
            d["trials"][0].update(emg=str(clipped)),
            d["emg"].setdefault("settings", {}).update(bad_channels="warn"),
        ),
    )
    assert main(["human", "analyze", str(warned), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["trials"][trial["name"]]["emg_clipped_channels"]


def test_a_garbled_truth_or_a_missing_file_is_found_before_any_work(
    session: Path, tmp_path: Path, capsys
):
    (tmp_path / "a").mkdir()
    garbled = tmp_path / "a" / "truth_bad.json"
    garbled.write_text('{"gains_Nm_per_V": {}, "trials": {')
    path = _edited(session, tmp_path / "a", lambda d: d.update(truth=str(garbled)))
    assert main(["human", "analyze", str(path), "--out", str(tmp_path / "D"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "truth file" in err and "not JSON" in err and err.count("\n") == 1
    (tmp_path / "b").mkdir()
    last = yaml.safe_load((session / "session.yaml").read_text())["trials"][-1]["name"]
    path = _edited(session, tmp_path / "b", lambda d: d["trials"][-1].update(emg="gone.csv"))
    assert main(["human", "analyze", str(path), "--out", str(tmp_path / "D"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"trial {last}'s EMG file" in err and "gone.csv" in err and "does not exist" in err
    assert not (tmp_path / "D").exists()
