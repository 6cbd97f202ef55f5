"""The analysis against a synthetic subject's truth: gains, the user's own torque, the ratios.

Kept apart from the analysis itself: a real session has no truth, and nothing the analysis
computes may depend on it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.human.strategy import ratio_statistics
from exobench.human.trial_analysis import TrialAnalysis

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TrialTruth:
    """One device trial against the truth.

    Attributes:
        own_torque_rms_error_pct: RMS error of the user's own torque, % of its true peak.
        ratio_mean_truth: True ``τ_joint / max|τ_dyn|`` mean over the supported window.
        ratio_sd_truth: Its standard deviation.
    """

    own_torque_rms_error_pct: float
    ratio_mean_truth: float
    ratio_sd_truth: float

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it beside the trial's figures."""
        return {
            "own_torque_rms_error_pct": self.own_torque_rms_error_pct,
            "ratio_mean_truth": self.ratio_mean_truth,
            "ratio_sd_truth": self.ratio_sd_truth,
        }


@dataclass(frozen=True)
class TruthComparison:
    """The session against its truth.

    Attributes:
        gains_truth: True gains per channel, in normalized-activity units [N·m].
        gains_error_pct: Identified minus true, % of true, per channel.
        trials: Each device trial against the truth.
        per_load_ratios: True ratio mean and standard deviation per load key (``5kg``).
    """

    gains_truth: dict[str, float]
    gains_error_pct: dict[str, float]
    trials: dict[str, TrialTruth] = field(default_factory=dict)
    per_load_ratios: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def own_torque_rms_error_pct(self) -> float | None:
        """The worst device trial's own-torque error [%] (None without device trials)."""
        errors = [t.own_torque_rms_error_pct for t in self.trials.values()]
        return max(errors) if errors else None


def compare_with_truth(
    truth_file: Path,
    channels: tuple[str, ...],
    gains_Nm: FloatArray,
    normalization_V: FloatArray,
    trials: dict[str, TrialAnalysis],
    own_torque_Nm: dict[str, FloatArray],
    windows_s: dict[str, tuple[float, float]],
) -> TruthComparison:
    """Compare the analysis with the truth that `write_synthetic_session` saved.

    Args:
        truth_file: The session's truth (JSON).
        channels: The EMG channels, in gain order.
        gains_Nm: The identified gains [N·m per unit activity].
        normalization_V: The activity normalization per channel [V].
        trials: Every trial's analysis.
        own_torque_Nm: The user's own torque per trial [N·m].
        windows_s: The supported window of each device trial [s].

    Returns:
        The comparison.
    """
    truth = json.loads(truth_file.read_text())
    per_volt = truth["gains_Nm_per_V"]
    gains_truth = [per_volt[c] * n for c, n in zip(channels, normalization_V, strict=True)]
    comparison = TruthComparison(
        gains_truth=dict(zip(channels, gains_truth, strict=True)),
        gains_error_pct={
            c: float(100 * (g - t) / t)
            for c, g, t in zip(channels, gains_Nm, gains_truth, strict=True)
        },
    )
    ratios: dict[str, list[FloatArray]] = {}
    for name, window in windows_s.items():
        result, own = trials[name], own_torque_Nm[name]
        true = truth["trials"][name]
        own_true = np.interp(result.times_s, true["times_s"], true["tau_own_Nm"])
        dyn_true = np.interp(result.times_s, true["times_s"], true["tau_dyn_Nm"])
        error = np.sqrt(np.mean((own - own_true) ** 2)) / np.max(np.abs(own_true))
        stats = ratio_statistics(result.times_s, dyn_true, own_true, window)
        comparison.trials[name] = TrialTruth(float(100 * error), stats.mean, stats.sd)
        inside = (result.times_s >= window[0]) & (result.times_s <= window[1])
        key = f"{result.config.load_kg:g}kg"
        ratios.setdefault(key, []).append(own_true[inside] / np.max(np.abs(dyn_true)))
    for key, parts in ratios.items():
        values = np.concatenate(parts)
        comparison.per_load_ratios[key] = (float(values.mean()), float(values.std()))
    return comparison
