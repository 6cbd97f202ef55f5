"""The Chapter 2 analysis of a session: lumbar moment, EMG gains, the user's own torque.

`analyze_session` runs the chain on `session.yaml`, one stage per module: the subject's model
(`subject_model`), markers → inverse kinematics → smoothed angles → L5/S1 moment
(`lumbar_moment`), EMG → IEMG → normalized activities (`muscle_activity`), gains from the
no-device trials and the user's own torque with the device (`strategy`), the ratio statistics
per load and the verdict on Assumption 2 (`strategy_summary`), and, for a synthetic subject, the
comparison with its truth (`truth_comparison`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import SignalError
from exobench.human.emg import envelope_at
from exobench.human.lumbar_moment import TrialMoment, session_moments
from exobench.human.muscle_activity import SessionEnvelopes, session_envelopes
from exobench.human.opensim_model import import_opensim
from exobench.human.session import HumanSessionConfig
from exobench.human.session_files import check_session_files
from exobench.human.strategy import identify_gains, own_torque
from exobench.human.strategy_summary import HumanSummary, summarize_strategy
from exobench.human.subject_model import subject_model
from exobench.human.trial_analysis import TrialAnalysis
from exobench.human.truth_comparison import compare_with_truth
from exobench.io.file_context import naming_file

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SessionAnalysis:
    """The result of `analyze_session`.

    Attributes:
        summary: The figures (``summary.as_json()`` is ``summary.json``).
        trials: Every trial's analysis, in session order.
        own_torque_Nm: The user's own torque per trial, ``Σ e_i F_i l_i`` (Eq. 2.4) [N·m].
    """

    summary: HumanSummary
    trials: dict[str, TrialAnalysis]
    own_torque_Nm: dict[str, FloatArray]


def _backend_name(session: HumanSessionConfig) -> str:
    if session.opensim is None:
        return "exobench (Pinocchio RNEA, top-down)"
    return f"OpenSim {import_opensim().__version__} (InverseKinematicsTool, InverseDynamicsTool)"


def _trial_analyses(
    session: HumanSessionConfig,
    root: Path,
    moments: dict[str, TrialMoment],
    emg: SessionEnvelopes,
) -> dict[str, TrialAnalysis]:
    """Join each trial's moment with its activities at the frame times."""
    trials = {}
    for trial in session.trials:
        moment, envelope = moments[trial.name], emg.envelopes[trial.name]
        bad = [q for q in envelope.quality if q.clipped]
        if bad and session.emg.settings.bad_channels == "error":
            named = ", ".join(
                f"{q.channel} ({100 * q.clipped_fraction:.1f} % at the rail, flat for "
                f"{q.longest_flat_s:.2f} s)"
                for q in bad
            )
            raise SignalError(
                f"trial {trial.name}: EMG clipped, saturated or dead: {named}",
                hint="check the amplifier's gain and the electrodes, or set "
                "emg.settings.bad_channels: warn to analyse it anyway",
            )
        with naming_file(root / trial.emg):
            # The EMG must cover the motion's frames (a shifted file does not).
            activities = envelope_at(envelope, moment.times_s) / emg.normalization_V
        trials[trial.name] = TrialAnalysis(
            trial,
            moment.times_s,
            moment.trunk_flexion_rad,
            moment.tau_dyn_Nm,
            moment.tau_dyn_bottom_up_Nm,
            activities,
            moment.marker_rms_m,
            moment.gaps_filled,
            moment.gaps_left,
            tuple(q.channel for q in envelope.quality if q.clipped),
        )
    return trials


def analyze_session(
    session: HumanSessionConfig, root: Path, progress: Callable[[str], None] | None = None
) -> SessionAnalysis:
    """Run the Chapter 2 analysis.

    Args:
        session: The validated session.
        root: The folder the session's paths are relative to.
        progress: Called with a line of text at each stage.

    Returns:
        The summary and the per-trial results (arrays, for the plots and tables).
    """
    say = progress or (lambda _: None)
    check_session_files(session, root)
    human = subject_model(session, root)
    moments = session_moments(human, session, root, say)
    emg = session_envelopes(session, root, say)
    trials = _trial_analyses(session, root, moments, emg)
    say("identifying gains")
    no_device = [t.name for t in session.trials if not t.device]
    fit = identify_gains(
        [trials[name].activities for name in no_device],
        [trials[name].tau_dyn_Nm for name in no_device],
    )
    own = {name: own_torque(fit.gains_Nm, result.activities) for name, result in trials.items()}
    summary = summarize_strategy(
        session, _backend_name(session), fit, emg.normalization_V, trials, own
    )
    if session.truth is not None:
        comparison = compare_with_truth(
            root / session.truth,
            session.emg.channels,
            fit.gains_Nm,
            emg.normalization_V,
            trials,
            own,
            {n: t.ratio.window_s for n, t in summary.trials.items() if t.ratio is not None},
        )
        summary = replace(summary, truth=comparison)
    return SessionAnalysis(summary, trials, own)
