"""Results no body can produce make the verdict say the input is suspect (issue 14, class 2)."""

from exobench.human.strategy_summary import TrialFigures, suspect_inputs


def _trial(rms=0.01, moment=180.0):
    return TrialFigures(
        load_kg=5.0,
        device=True,
        tau_dyn_peak_Nm=moment,
        marker_rms_m=rms,
        marker_gaps_filled=0,
        marker_gaps_left=0,
        emg_clipped_channels=(),
    )


def test_plausible_results_raise_nothing():
    assert suspect_inputs({"a": _trial()}, fit_r2=0.9) == []


def test_each_implausible_result_is_named():
    found = suspect_inputs(
        {"mm": _trial(rms=482.0), "huge": _trial(moment=41749.0), "ok": _trial()}, fit_r2=0.02
    )
    assert len(found) == 3
    assert "trial mm: marker RMS 4.82e+04 cm" in found[0] and "units" in found[0]
    assert "trial huge: lumbar moment 4.175e+04 N·m" in found[1]
    assert "R² = 0.02" in found[2]
    # NaN is no number a body makes either.
    assert suspect_inputs({"nan": _trial(rms=float("nan"))}, fit_r2=float("nan"))
