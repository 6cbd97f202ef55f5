"""The figures of the human strategy (METHOD.md Chapter 2.5–2.6): per trial, per load, verdict."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.human.session import HumanSessionConfig
from exobench.human.strategy import GainFit, ratio_statistics, supported_window
from exobench.human.trial_analysis import TrialAnalysis
from exobench.human.truth_comparison import TruthComparison

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SupportedRatio:
    """``τ_joint / max|τ_dyn|`` of a device trial over its supported window.

    Attributes:
        ratio_mean: Mean of the ratio [-].
        ratio_sd: Its standard deviation [-].
        window_s: The supported window [s].
        device_share_mean: Mean share of ``τ_dyn`` the device carries [-].
    """

    ratio_mean: float
    ratio_sd: float
    window_s: tuple[float, float]
    device_share_mean: float


@dataclass(frozen=True)
class TrialFigures:
    """One trial's figures.

    Attributes:
        load_kg: The load lifted [kg].
        device: Whether the device was worn.
        tau_dyn_peak_Nm: Peak L5/S1 extension moment [N·m].
        marker_rms_m: RMS marker error of the IK [m] (None when angles were read).
        marker_gaps_filled: Marker gaps filled.
        marker_gaps_left: Marker gaps too long to fill.
        emg_clipped_channels: EMG channels found clipped.
        bottom_up_rms_difference_Nm: Bottom-up minus top-down moment, RMS [N·m] (None: no
            force plates).
        ratio: The supported ratio (device trials only).
    """

    load_kg: float
    device: bool
    tau_dyn_peak_Nm: float
    marker_rms_m: float | None
    marker_gaps_filled: int
    marker_gaps_left: int
    emg_clipped_channels: tuple[str, ...]
    bottom_up_rms_difference_Nm: float | None = None
    ratio: SupportedRatio | None = None

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        data: dict[str, Any] = {
            "load_kg": self.load_kg,
            "device": self.device,
            "tau_dyn_peak_Nm": self.tau_dyn_peak_Nm,
            "marker_rms_m": self.marker_rms_m,
            "marker_gaps_filled": self.marker_gaps_filled,
            "marker_gaps_left": self.marker_gaps_left,
            "emg_clipped_channels": list(self.emg_clipped_channels),
        }
        if self.bottom_up_rms_difference_Nm is not None:
            data["bottom_up_rms_difference_Nm"] = self.bottom_up_rms_difference_Nm
        if self.ratio is not None:
            data["ratio_mean"] = self.ratio.ratio_mean
            data["ratio_sd"] = self.ratio.ratio_sd
            data["window_s"] = list(self.ratio.window_s)
            data["device_share_mean"] = self.ratio.device_share_mean
        return data


@dataclass(frozen=True)
class LoadRatio:
    """The ratio over all device trials of one load.

    Attributes:
        load_kg: The load [kg].
        trials: Its device trials.
        ratio_mean: Mean of ``τ_joint / max|τ_dyn|`` over their supported windows [-].
        ratio_sd: Its standard deviation [-].
    """

    load_kg: float
    trials: tuple[str, ...]
    ratio_mean: float
    ratio_sd: float


@dataclass(frozen=True)
class HumanSummary:
    """The figures of the Chapter 2 analysis (``summary.json`` of ``exobench human analyze``).

    Attributes:
        inverse_dynamics: Which inverse dynamics ran.
        channels: The EMG channels.
        gains: ``F_i l_i`` per channel [N·m per unit of normalized activity].
        normalization_V: The envelope value that counts as activity 1 [V].
        fit_r2: R² of the gain fit.
        fit_rms_Nm: Its RMS residual [N·m].
        fit_samples: Samples it used.
        per_load: The ratio per load key (``5kg``).
        trials: Each trial's figures.
        assumption2_threshold: Largest ratio mean for which the user relaxes.
        assumption2_holds: Whether every load's ratio mean is within it.
        assumption2_verdict: The verdict in words.
        truth: The comparison with a synthetic subject's truth (None: a real session).
    """

    inverse_dynamics: str
    channels: tuple[str, ...]
    gains: dict[str, float]
    normalization_V: dict[str, float]
    fit_r2: float
    fit_rms_Nm: float
    fit_samples: int
    per_load: dict[str, LoadRatio]
    trials: dict[str, TrialFigures]
    assumption2_threshold: float
    assumption2_holds: bool
    assumption2_verdict: str
    truth: TruthComparison | None = field(default=None)

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it (the truth's figures beside the analysis's)."""
        truth = self.truth
        per_load: dict[str, Any] = {}
        for key, group in self.per_load.items():
            entry: dict[str, Any] = {
                "load_kg": group.load_kg,
                "trials": list(group.trials),
                "ratio_mean": group.ratio_mean,
                "ratio_sd": group.ratio_sd,
            }
            if truth is not None and key in truth.per_load_ratios:
                entry["ratio_mean_truth"], entry["ratio_sd_truth"] = truth.per_load_ratios[key]
            per_load[key] = entry
        trials: dict[str, Any] = {}
        for name, figures in self.trials.items():
            trials[name] = figures.as_json()
            if truth is not None and name in truth.trials:
                trials[name] |= truth.trials[name].as_json()
        data: dict[str, Any] = {
            "inverse_dynamics": self.inverse_dynamics,
            "channels": list(self.channels),
            "gains": self.gains,
            "gains_unit": "N·m per unit of normalized activity (F_i l_i, Eq. 2.6)",
            "normalization_V": self.normalization_V,
            "fit_r2": self.fit_r2,
            "fit_rms_Nm": self.fit_rms_Nm,
            "fit_samples": self.fit_samples,
            "per_load": per_load,
            "trials": trials,
            "assumption2_threshold": self.assumption2_threshold,
            "assumption2_holds": self.assumption2_holds,
            "assumption2_verdict": self.assumption2_verdict,
        }
        if truth is not None:
            data["gains_truth"] = truth.gains_truth
            data["gains_error_pct"] = truth.gains_error_pct
            data["own_torque_rms_error_pct"] = truth.own_torque_rms_error_pct
        return data


def _trial_figures(result: TrialAnalysis, own: FloatArray) -> TrialFigures:
    bottom_up = None
    if result.tau_dyn_bottom_up_Nm is not None:
        difference = result.tau_dyn_bottom_up_Nm - result.tau_dyn_Nm
        bottom_up = float(np.sqrt(np.mean(difference**2)))
    ratio = None
    if result.config.device:
        window = supported_window(result.times_s, result.trunk_flexion_rad)
        stats = ratio_statistics(result.times_s, result.tau_dyn_Nm, own, window)
        ratio = SupportedRatio(stats.mean, stats.sd, window, stats.device_share_mean)
    return TrialFigures(
        load_kg=result.config.load_kg,
        device=result.config.device,
        tau_dyn_peak_Nm=float(np.max(result.tau_dyn_Nm)),
        marker_rms_m=result.marker_rms_m,
        marker_gaps_filled=result.gaps_filled,
        marker_gaps_left=result.gaps_left,
        emg_clipped_channels=result.emg_clipped,
        bottom_up_rms_difference_Nm=bottom_up,
        ratio=ratio,
    )


SUSPECT_MARKER_RMS_M = 0.05
"""Marker RMS after inverse kinematics beyond which the markers fit no body [m] (a good fit is
1–2 cm; skin motion and placement rarely add more than a couple)."""

SUSPECT_MOMENT_NM = 600.0
"""Lumbar extension moment no person makes [N·m] (weightlifters' L5/S1 peaks are ~400 N·m)."""

SUSPECT_FIT_R2 = 0.3
"""EMG-to-torque fit below which the EMG does not explain the moment [-]."""


def suspect_inputs(figures: dict[str, TrialFigures], fit_r2: float) -> list[str]:
    """What in the results says the input is nonsense (wrong units, wrong files), in words."""
    found = []
    for name, entry in figures.items():
        if entry.marker_rms_m is not None and not entry.marker_rms_m <= SUSPECT_MARKER_RMS_M:
            found.append(
                f"trial {name}: marker RMS {100 * entry.marker_rms_m:.3g} cm after inverse "
                f"kinematics (a body fits within {100 * SUSPECT_MARKER_RMS_M:g} cm; are the "
                "marker units right?)"
            )
        if not abs(entry.tau_dyn_peak_Nm) <= SUSPECT_MOMENT_NM:
            found.append(
                f"trial {name}: lumbar moment {entry.tau_dyn_peak_Nm:.4g} N·m, beyond what a body "
                f"makes ({SUSPECT_MOMENT_NM:g} N·m; are the units, the load or the angles right?)"
            )
    if not fit_r2 >= SUSPECT_FIT_R2:
        found.append(
            f"the EMG explains the lumbar moment with R² = {fit_r2:.2f} (< {SUSPECT_FIT_R2:g}; are "
            "the EMG channels and their units right?)"
        )
    return found


def summarize_strategy(
    session: HumanSessionConfig,
    backend: str,
    fit: GainFit,
    normalization_V: FloatArray,
    trials: dict[str, TrialAnalysis],
    own_torque_Nm: dict[str, FloatArray],
) -> HumanSummary:
    """Per-trial figures, the ratio ``τ_joint / max|τ_dyn|`` per load and the Assumption 2 verdict.

    Args:
        session: The validated session.
        backend: Which inverse dynamics ran.
        fit: The identified gains.
        normalization_V: The activity normalization per channel [V].
        trials: Every trial's analysis, in session order.
        own_torque_Nm: The user's own torque per trial [N·m].

    Returns:
        The summary (no truth comparison yet).
    """
    channels = session.emg.channels
    figures = {name: _trial_figures(r, own_torque_Nm[name]) for name, r in trials.items()}
    grouped: dict[str, list[str]] = {}
    for name, entry in figures.items():
        if entry.ratio is not None:
            grouped.setdefault(f"{entry.load_kg:g}kg", []).append(name)
    per_load: dict[str, LoadRatio] = {}
    for key, names in grouped.items():
        parts = []
        for name in names:
            result, window = trials[name], figures[name].ratio
            assert window is not None
            t0, t1 = window.window_s
            inside = (result.times_s >= t0) & (result.times_s <= t1)
            parts.append(own_torque_Nm[name][inside] / np.max(np.abs(result.tau_dyn_Nm)))
        values = np.concatenate(parts)
        load = figures[names[0]].load_kg
        per_load[key] = LoadRatio(load, tuple(names), float(values.mean()), float(values.std()))
    threshold = session.assumption2_threshold
    worst = max((g.ratio_mean for g in per_load.values()), default=float("nan"))
    judged = (
        "relaxes and lets the device carry the trunk"
        if worst <= threshold
        else "still makes a large part of the lumbar torque"
    )
    with_device = any(result.config.device for result in trials.values())
    suspect = suspect_inputs(figures, fit.r2)
    if suspect:
        verdict = "the input is suspect, no conclusion drawn: " + "; ".join(suspect)
    elif not with_device:
        verdict = "no trial with the device"
    else:
        verdict = f"the user {judged}: largest ratio mean {worst:.3f} vs threshold {threshold:.2f}"
    return HumanSummary(
        inverse_dynamics=backend,
        channels=tuple(channels),
        gains=dict(zip(channels, fit.gains_Nm.tolist(), strict=True)),
        normalization_V=dict(zip(channels, normalization_V.tolist(), strict=True)),
        fit_r2=fit.r2,
        fit_rms_Nm=fit.rms_Nm,
        fit_samples=fit.n_samples,
        per_load=per_load,
        trials=figures,
        assumption2_threshold=threshold,
        assumption2_holds=with_device and not suspect and bool(worst <= threshold),
        assumption2_verdict=verdict,
    )
