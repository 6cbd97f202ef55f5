"""The whole Chapter 2 chain on the synthetic subject, against its truth."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from exobench.errors import IdentificationError
from exobench.human.analysis import analyze_session
from exobench.human.session import load_session
from exobench.human.strategy import identify_gains, ratio_statistics
from exobench.human.synthetic import write_synthetic_session


@pytest.fixture(scope="module")
def analyzed(tmp_path_factory):
    root = tmp_path_factory.mktemp("session")
    write_synthetic_session(root)
    summary = analyze_session(load_session(root / "session.yaml"), root).summary.as_json()
    return root, summary


def test_gains_recovered(analyzed) -> None:
    _, summary = analyzed
    for channel, error in summary["gains_error_pct"].items():
        assert abs(error) < 3.0, channel
    assert summary["fit_r2"] > 0.98


def test_ratio_matches_truth(analyzed) -> None:
    _, summary = analyzed
    for group in summary["per_load"].values():
        assert abs(group["ratio_mean"] - group["ratio_mean_truth"]) < 0.01
    assert summary["assumption2_holds"] is True
    assert summary["assumption2_threshold"] == 0.15


def test_own_torque_close_to_truth(analyzed) -> None:
    # The measure: RMS error of the user's own torque with the device, as a percentage
    # of the true own torque's peak, in every device trial (the summary keeps the worst).
    root, summary = analyzed
    truth = json.loads((root / "truth.json").read_text())
    errors = [e["own_torque_rms_error_pct"] for e in summary["trials"].values() if e["device"]]
    assert len(errors) == 4
    assert max(errors) < 5.0
    assert summary["own_torque_rms_error_pct"] == max(errors)
    for name, entry in summary["trials"].items():
        if entry["device"]:
            peak_dyn = max(truth["trials"][name]["tau_dyn_Nm"])
            peak_own = max(truth["trials"][name]["tau_own_Nm"])
            # In N·m: within 1 % of τ_dyn's peak.
            assert entry["own_torque_rms_error_pct"] * peak_own / peak_dyn < 1.0


def test_bottom_up_agrees(analyzed) -> None:
    _, summary = analyzed
    for entry in summary["trials"].values():
        assert entry["bottom_up_rms_difference_Nm"] < 5.0
        assert entry["marker_rms_m"] < 0.005


def test_identify_gains_exact_and_errors() -> None:
    rng = np.random.default_rng(0)
    e = rng.uniform(0, 1, size=(200, 2))
    fit = identify_gains([e], [e @ np.array([100.0, 50.0])])
    np.testing.assert_allclose(fit.gains_Nm, [100.0, 50.0])
    assert fit.r2 == pytest.approx(1.0)
    with pytest.raises(IdentificationError, match="no trial without the device"):
        identify_gains([], [])
    with pytest.raises(IdentificationError, match="proportional"):
        identify_gains([np.column_stack([e[:, 0], 2 * e[:, 0]])], [e[:, 0]])
    stats = ratio_statistics(np.arange(10.0), np.full(10, 100.0), np.full(10, 10.0), (2.0, 5.0))
    assert stats.mean == pytest.approx(0.1) and stats.sd == pytest.approx(0.0)


def test_deterministic(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    write_synthetic_session(a)
    write_synthetic_session(b)
    for name in ("squat_5kg_device_emg.csv", "truth.json", "squat_5kg_device_markers.trc"):
        assert (a / name).read_bytes() == (b / name).read_bytes()
