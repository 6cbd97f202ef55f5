"""The figures of the human strategy (METHOD.md Chapter 2.5–2.6): per trial, per load, verdict."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.human.session import HumanSessionConfig
from exobench.human.strategy import GainFit, ratio_statistics, supported_window
from exobench.human.trial_analysis import TrialAnalysis

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class StrategySummary:
    """The strategy figures.

    Attributes:
        summary: What ``summary.json`` holds (before any truth comparison).
        windows_s: The supported window of each device trial [s].
    """

    summary: dict[str, Any]
    windows_s: dict[str, tuple[float, float]]


def _trial_entry(result: TrialAnalysis) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "load_kg": result.config.load_kg,
        "device": result.config.device,
        "tau_dyn_peak_Nm": float(np.max(result.tau_dyn_Nm)),
        "marker_rms_m": result.marker_rms_m,
        "marker_gaps_filled": result.gaps_filled,
        "marker_gaps_left": result.gaps_left,
        "emg_clipped_channels": list(result.emg_clipped),
    }
    if result.tau_dyn_bottom_up_Nm is not None:
        difference = result.tau_dyn_bottom_up_Nm - result.tau_dyn_Nm
        entry["bottom_up_rms_difference_Nm"] = float(np.sqrt(np.mean(difference**2)))
    return entry


def summarize_strategy(
    session: HumanSessionConfig,
    backend: str,
    fit: GainFit,
    normalization_V: FloatArray,
    trials: dict[str, TrialAnalysis],
    own_torque_Nm: dict[str, FloatArray],
) -> StrategySummary:
    """Per-trial figures, the ratio ``τ_joint / max|τ_dyn|`` per load and the Assumption 2 verdict.

    Args:
        session: The validated session.
        backend: Which inverse dynamics ran.
        fit: The identified gains.
        normalization_V: The activity normalization per channel [V].
        trials: Every trial's analysis, in session order.
        own_torque_Nm: The user's own torque per trial [N·m].

    Returns:
        The summary and the supported windows.
    """
    channels = session.emg.channels
    per_trial: dict[str, Any] = {}
    per_load: dict[str, dict[str, Any]] = {}
    ratios: dict[str, list[FloatArray]] = {}
    windows: dict[str, tuple[float, float]] = {}
    for name, result in trials.items():
        entry = _trial_entry(result)
        if result.config.device:
            own = own_torque_Nm[name]
            window = supported_window(result.times_s, result.trunk_flexion_rad)
            windows[name] = window
            stats = ratio_statistics(result.times_s, result.tau_dyn_Nm, own, window)
            entry.update(
                ratio_mean=stats.mean,
                ratio_sd=stats.sd,
                window_s=list(window),
                device_share_mean=stats.device_share_mean,
            )
            key = f"{result.config.load_kg:g}kg"
            group = per_load.setdefault(key, {"load_kg": result.config.load_kg, "trials": []})
            group["trials"].append(name)
            inside = (result.times_s >= window[0]) & (result.times_s <= window[1])
            ratios.setdefault(key, []).append(own[inside] / np.max(np.abs(result.tau_dyn_Nm)))
        per_trial[name] = entry
    for key, group in per_load.items():
        values = np.concatenate(ratios[key])
        group["ratio_mean"] = float(values.mean())
        group["ratio_sd"] = float(values.std())
    threshold = session.assumption2_threshold
    worst = max((g["ratio_mean"] for g in per_load.values()), default=float("nan"))
    judged = (
        "relaxes and lets the device carry the trunk"
        if worst <= threshold
        else "still makes a large part of the lumbar torque"
    )
    with_device = any(result.config.device for result in trials.values())
    summary: dict[str, Any] = {
        "inverse_dynamics": backend,
        "channels": list(channels),
        "gains": dict(zip(channels, fit.gains_Nm.tolist(), strict=True)),
        "gains_unit": "N·m per unit of normalized activity (F_i l_i, Eq. 2.6)",
        "normalization_V": dict(zip(channels, normalization_V.tolist(), strict=True)),
        "fit_r2": fit.r2,
        "fit_rms_Nm": fit.rms_Nm,
        "fit_samples": fit.n_samples,
        "per_load": per_load,
        "trials": per_trial,
        "assumption2_threshold": threshold,
        "assumption2_holds": with_device and bool(worst <= threshold),
        "assumption2_verdict": (
            "no trial with the device"
            if not with_device
            else f"the user {judged}: largest ratio mean {worst:.3f} vs threshold {threshold:.2f}"
        ),
    }
    return StrategySummary(summary, windows)
