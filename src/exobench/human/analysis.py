"""The Chapter 2 analysis of a session: lumbar moment, EMG gains, the user's own torque.

`analyze_session` runs the whole chain on `session.yaml`: markers → inverse kinematics →
smoothed angles → L5/S1 moment (top-down; bottom-up too where force plates exist), EMG →
IEMG → normalized activities at the frame times, gains from the no-device trials, the user's
own torque with the device, the ratio statistics per load and the verdict on Assumption 2.
"""

from __future__ import annotations

import contextlib
import json
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError, IdentificationError
from exobench.human.anthropometry import dimensions_from_height
from exobench.human.body import (
    LUMBAR_FLEXION,
    HumanModel,
    build_human_model,
    with_load_and_device,
)
from exobench.human.dynamics import GroundWrench, lumbar_moment_bottom_up, lumbar_moment_top_down
from exobench.human.emg import EmgEnvelope, envelope_at, process_emg, remove_noise_floor
from exobench.human.inverse_kinematics import solve_ik
from exobench.human.kinematics_filter import JointKinematics, smooth_and_differentiate
from exobench.human.marker_dimensions import dimensions_from_markers
from exobench.human.opensim_backend import opensim_trial
from exobench.human.opensim_model import import_opensim
from exobench.human.session import HumanSessionConfig, TrialConfig, worn_device
from exobench.human.strategy import (
    identify_gains,
    own_torque,
    ratio_statistics,
    supported_window,
)
from exobench.io.analog_data import AnalogData
from exobench.io.c3d import read_c3d
from exobench.io.emg_csv import read_emg_csv
from exobench.io.marker_data import MarkerData
from exobench.io.marker_gaps import fill_marker_gaps
from exobench.io.opensim_table import read_opensim_table
from exobench.io.trc import read_trc


@dataclass(frozen=True)
class TrialAnalysis:
    """What the analysis found in one trial.

    Attributes:
        config: The trial's entry in the session.
        times_s: (frames,) time [s].
        trunk_flexion_rad: (frames,) the trunk's forward inclination (pelvis tilt plus lumbar
            flexion), the thesis's "waist angle" [rad].
        tau_dyn_Nm: (frames,) L5/S1 extension moment, top-down [N·m].
        tau_dyn_bottom_up_Nm: (frames,) the same from the force plates, or None.
        activities: (frames x muscles) normalized activities.
        marker_rms_m: RMS marker error of the IK, or None when angles were read.
        gaps_filled: Marker gaps filled.
        gaps_left: Marker gaps too long to fill (left out of their frames' fit).
        emg_clipped: Channels found clipped.
    """

    config: TrialConfig
    times_s: NDArray[np.float64]
    trunk_flexion_rad: NDArray[np.float64]
    tau_dyn_Nm: NDArray[np.float64]
    tau_dyn_bottom_up_Nm: NDArray[np.float64] | None
    activities: NDArray[np.float64]
    marker_rms_m: float | None
    gaps_filled: int
    gaps_left: int
    emg_clipped: tuple[str, ...]


def _read_markers(path: Path) -> MarkerData:
    if path.suffix.lower() == ".c3d":
        return read_c3d(path).markers.without_prefix()
    return read_trc(path).without_prefix()


def _read_emg(path: Path) -> AnalogData:
    if path.suffix.lower() == ".c3d":
        return read_c3d(path).analogs
    return read_emg_csv(path)


def _ground(path: Path, times_s: NDArray[np.float64]) -> GroundWrench:
    table = read_opensim_table(path)
    force = np.column_stack([table.column(f"ground_force_v{a}") for a in "xyz"])
    cop = np.column_stack([table.column(f"ground_force_p{a}") for a in "xyz"])
    free = np.column_stack([table.column(f"ground_torque_{a}") for a in "xyz"])
    if len(table.times_s) != len(times_s) or np.max(np.abs(table.times_s - times_s)) > 1e-6:
        force = np.column_stack([np.interp(times_s, table.times_s, c) for c in force.T])
        cop = np.column_stack([np.interp(times_s, table.times_s, c) for c in cop.T])
        free = np.column_stack([np.interp(times_s, table.times_s, c) for c in free.T])
    return GroundWrench.from_center_of_pressure(force, cop, free)


@dataclass(frozen=True)
class _TrialMoment:
    """One trial's kinematic side, from exobench or OpenSim."""

    times: NDArray[np.float64]
    tau: NDArray[np.float64]
    bottom_up: NDArray[np.float64] | None
    rms: float | None
    filled: int
    left: int
    flexion: NDArray[np.float64]


def _filled_markers(
    trial: TrialConfig, root: Path, session: HumanSessionConfig, names: tuple[str, ...] | None
) -> tuple[MarkerData, int, int]:
    """The trial's markers (only `names` when given), short gaps filled."""
    if trial.markers is None:
        raise DataFileError(
            f"trial {trial.name!r} has neither markers nor kinematics",
            hint="give the trial a markers file (TRC/C3D) or a kinematics .mot",
        )
    markers = _read_markers(root / trial.markers)
    filled = fill_marker_gaps(
        markers if names is None else markers.select(names), session.marker_gap_max_s
    )
    return filled.markers, len(filled.filled), len(filled.unfilled)


def _kinematics(
    human: HumanModel, trial: TrialConfig, root: Path, session: HumanSessionConfig
) -> tuple[JointKinematics, float | None, int, int]:
    if trial.kinematics is not None:
        table = read_opensim_table(root / trial.kinematics)
        q = np.column_stack([table.column(name) for name in human.coordinate_names])
        kinematics = smooth_and_differentiate(table.times_s, q, session.kinematics_cutoff_hz)
        return kinematics, None, 0, 0
    markers, filled, left = _filled_markers(trial, root, session, human.markers)
    ik = solve_ik(human, markers)
    kinematics = smooth_and_differentiate(ik.times_s, ik.q, session.kinematics_cutoff_hz)
    return kinematics, ik.rms_m, filled, left


def _exobench_moment(
    human: HumanModel,
    trial: TrialConfig,
    root: Path,
    session: HumanSessionConfig,
    say: Callable[[str], None],
) -> _TrialMoment:
    say(f"{trial.name}: kinematics")
    kinematics, rms, filled, left = _kinematics(human, trial, root, session)
    model = with_load_and_device(human, trial.load_kg, worn_device(session, trial))
    say(f"{trial.name}: inverse dynamics")
    bottom_up = None
    if trial.force_plates is not None:
        bottom_up = lumbar_moment_bottom_up(
            model, kinematics, _ground(root / trial.force_plates, kinematics.times_s)
        )
    names = human.coordinate_names
    return _TrialMoment(
        times=kinematics.times_s,
        tau=lumbar_moment_top_down(model, kinematics),
        bottom_up=bottom_up,
        rms=rms,
        filled=filled,
        left=left,
        flexion=kinematics.q[:, names.index("pelvis_tilt")]
        + kinematics.q[:, names.index(LUMBAR_FLEXION)],
    )


def _opensim_moment(
    human: HumanModel, trial: TrialConfig, root: Path, session: HumanSessionConfig, workdir: Path
) -> _TrialMoment:
    table = None
    markers = None
    filled = left = 0
    if trial.kinematics is not None:
        table = read_opensim_table(root / trial.kinematics)
    else:
        markers, filled, left = _filled_markers(trial, root, session, None)
    folder = workdir / trial.name
    folder.mkdir()
    result = opensim_trial(human, trial, session, root, markers, table, folder)
    return _TrialMoment(
        times=result.times_s,
        tau=result.tau_dyn_Nm,
        bottom_up=None,
        rms=result.marker_rms_m,
        filled=filled,
        left=left,
        flexion=result.trunk_flexion_rad,
    )


def _backend_name(session: HumanSessionConfig) -> str:
    if session.opensim is None:
        return "exobench (Pinocchio RNEA, top-down)"
    return f"OpenSim {import_opensim().__version__} (InverseKinematicsTool, InverseDynamicsTool)"


def analyze_session(
    session: HumanSessionConfig, root: Path, progress: Callable[[str], None] | None = None
) -> dict[str, Any]:
    """Run the Chapter 2 analysis.

    Args:
        session: The validated session.
        root: The folder the session's paths are relative to.
        progress: Called with a line of text at each stage.

    Returns:
        The summary (what `summary.json` holds) with the per-trial results under
        ``"_trials"`` (arrays, for the plots and tables).
    """
    say = progress or (lambda _: None)
    subject = session.subject
    if subject.scale_from_markers:
        first = next((t for t in session.trials if t.markers), None)
        if first is None or first.markers is None:
            raise DataFileError("scale_from_markers needs a trial with markers")
        dimensions = dimensions_from_markers(
            _read_markers(root / first.markers), subject.height_m, subject.mass_kg, subject.sex
        )
    else:
        dimensions = dimensions_from_height(subject.height_m, subject.mass_kg, subject.sex)
    human = build_human_model(dimensions)
    settings = session.emg.settings
    channels = session.emg.channels
    floor = None
    if session.emg.rest is not None and settings.remove_noise_floor:
        rest = process_emg(_read_emg(root / session.emg.rest), channels, settings)
        floor = np.mean(rest.values_V, axis=0)

    envelopes: dict[str, EmgEnvelope] = {}
    partial: dict[str, _TrialMoment] = {}
    # OpenSim's tools work on files: a scratch folder for them, gone when the analysis ends.
    scratch_folder = (
        tempfile.TemporaryDirectory(prefix="exobench-opensim-")
        if session.opensim is not None
        else contextlib.nullcontext("")
    )
    with scratch_folder as scratch:
        for trial in session.trials:
            if session.opensim is not None:
                say(f"{trial.name}: OpenSim inverse kinematics and dynamics")
                partial[trial.name] = _opensim_moment(human, trial, root, session, Path(scratch))
            else:
                partial[trial.name] = _exobench_moment(human, trial, root, session, say)
            say(f"{trial.name}: EMG")
            envelope = process_emg(_read_emg(root / trial.emg), channels, settings)
            values = (
                envelope.values_V if floor is None else remove_noise_floor(envelope.values_V, floor)
            )
            envelopes[trial.name] = EmgEnvelope(
                envelope.names, envelope.times_s, values, envelope.quality
            )

    no_device = [t for t in session.trials if not t.device]
    with_device = [t for t in session.trials if t.device]
    if not no_device:
        raise IdentificationError(
            "the session has no trial without the device: the EMG gains cannot be identified",
            hint="add a trial with device: false",
        )
    if settings.normalization == "mvc":
        if session.emg.mvc is None:
            raise IdentificationError("normalization 'mvc' needs emg.mvc, the MVC trial's file")
        mvc = process_emg(_read_emg(root / session.emg.mvc), channels, settings)
        mvc_values = mvc.values_V if floor is None else remove_noise_floor(mvc.values_V, floor)
        normalization = np.max(mvc_values, axis=0)
    else:
        normalization = np.max(np.vstack([envelopes[t.name].values_V for t in no_device]), axis=0)

    trials: dict[str, TrialAnalysis] = {}
    for trial in session.trials:
        p = partial[trial.name]
        activity = envelope_at(envelopes[trial.name], p.times) / normalization
        trials[trial.name] = TrialAnalysis(
            trial,
            p.times,
            p.flexion,
            p.tau,
            p.bottom_up,
            activity,
            p.rms,
            p.filled,
            p.left,
            tuple(q.channel for q in envelopes[trial.name].quality if q.clipped),
        )
    say("identifying gains")
    fit = identify_gains(
        [trials[t.name].activities for t in no_device],
        [trials[t.name].tau_dyn_Nm for t in no_device],
    )
    truth = json.loads((root / session.truth).read_text()) if session.truth else None

    own_by_trial: dict[str, NDArray[np.float64]] = {}
    per_trial: dict[str, Any] = {}
    per_load: dict[str, dict[str, Any]] = {}
    own_errors = []
    for trial in session.trials:
        result = trials[trial.name]
        own = own_torque(fit.gains_Nm, result.activities)
        own_by_trial[trial.name] = own
        entry: dict[str, Any] = {
            "load_kg": trial.load_kg,
            "device": trial.device,
            "tau_dyn_peak_Nm": float(np.max(result.tau_dyn_Nm)),
            "marker_rms_m": result.marker_rms_m,
            "marker_gaps_filled": result.gaps_filled,
            "marker_gaps_left": result.gaps_left,
            "emg_clipped_channels": list(result.emg_clipped),
        }
        if result.tau_dyn_bottom_up_Nm is not None:
            difference = result.tau_dyn_bottom_up_Nm - result.tau_dyn_Nm
            entry["bottom_up_rms_difference_Nm"] = float(np.sqrt(np.mean(difference**2)))
        if trial.device:
            window = supported_window(result.times_s, result.trunk_flexion_rad)
            stats = ratio_statistics(result.times_s, result.tau_dyn_Nm, own, window)
            entry.update(
                ratio_mean=stats.mean,
                ratio_sd=stats.sd,
                window_s=list(window),
                device_share_mean=stats.device_share_mean,
            )
            if truth is not None:
                true = truth["trials"][trial.name]
                own_true = np.interp(result.times_s, true["times_s"], true["tau_own_Nm"])
                dyn_true = np.interp(result.times_s, true["times_s"], true["tau_dyn_Nm"])
                error = np.sqrt(np.mean((own - own_true) ** 2)) / np.max(np.abs(own_true))
                entry["own_torque_rms_error_pct"] = float(100 * error)
                own_errors.append(float(100 * error))
                true_stats = ratio_statistics(result.times_s, dyn_true, own_true, window)
                entry["ratio_mean_truth"] = true_stats.mean
                entry["ratio_sd_truth"] = true_stats.sd
            key = f"{trial.load_kg:g}kg"
            group = per_load.setdefault(
                key, {"load_kg": trial.load_kg, "trials": [], "_ratios": []}
            )
            group["trials"].append(trial.name)
            inside = (result.times_s >= window[0]) & (result.times_s <= window[1])
            group["_ratios"].append(own[inside] / np.max(np.abs(result.tau_dyn_Nm)))
            if truth is not None:
                group.setdefault("_truth", []).append(own_true[inside] / np.max(np.abs(dyn_true)))
        per_trial[trial.name] = entry
    for group in per_load.values():
        ratios = np.concatenate(group.pop("_ratios"))
        group["ratio_mean"] = float(ratios.mean())
        group["ratio_sd"] = float(ratios.std())
        if "_truth" in group:
            true_ratios = np.concatenate(group.pop("_truth"))
            group["ratio_mean_truth"] = float(true_ratios.mean())
            group["ratio_sd_truth"] = float(true_ratios.std())
    threshold = session.assumption2_threshold
    worst = max((g["ratio_mean"] for g in per_load.values()), default=float("nan"))
    judged = (
        "relaxes and lets the device carry the trunk"
        if worst <= threshold
        else "still makes a large part of the lumbar torque"
    )
    summary: dict[str, Any] = {
        "inverse_dynamics": _backend_name(session),
        "channels": list(channels),
        "gains": dict(zip(channels, fit.gains_Nm.tolist(), strict=True)),
        "gains_unit": "N·m per unit of normalized activity (F_i l_i, Eq. 2.6)",
        "normalization_V": dict(zip(channels, normalization.tolist(), strict=True)),
        "fit_r2": fit.r2,
        "fit_rms_Nm": fit.rms_Nm,
        "fit_samples": fit.n_samples,
        "per_load": per_load,
        "trials": per_trial,
        "assumption2_threshold": threshold,
        "assumption2_holds": bool(with_device) and bool(worst <= threshold),
        "assumption2_verdict": (
            "no trial with the device"
            if not with_device
            else f"the user {judged}: largest ratio mean {worst:.3f} vs threshold {threshold:.2f}"
        ),
    }
    if truth is not None:
        per_volt = truth["gains_Nm_per_V"]
        gains_truth = [per_volt[c] * n for c, n in zip(channels, normalization, strict=True)]
        summary["gains_truth"] = dict(zip(channels, gains_truth, strict=True))
        summary["gains_error_pct"] = {
            c: float(100 * (g - t) / t)
            for c, g, t in zip(channels, fit.gains_Nm, gains_truth, strict=True)
        }
        summary["own_torque_rms_error_pct"] = max(own_errors) if own_errors else None
    summary["_trials"] = {name: (trials[name], own_by_trial[name]) for name in trials}
    return summary
