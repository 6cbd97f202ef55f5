"""`check_session_files`: every file a session names exists and the truth parses, before any work.

A session's analysis reads its recordings trial by trial; a missing EMG file of the last trial,
or a garbled truth file (read only at the end, to compare), would otherwise be found after
minutes of inverse kinematics. This runs first and names the file and the trial.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from exobench.errors import DataFileError
from exobench.human.session import HumanSessionConfig
from exobench.io.input_file import require_input_file

TRUTH_TRIAL_KEYS = ("times_s", "tau_own_Nm", "tau_dyn_Nm")
"""What the truth holds for each device trial (`write_synthetic_session`)."""


def check_session_files(session: HumanSessionConfig, root: Path) -> None:
    """Check every file the session names, and the truth's content.

    Args:
        session: The validated session.
        root: The folder its paths are relative to.

    Raises:
        DataFileError: Naming the trial, the file and what is wrong with it.
    """
    for trial in session.trials:
        named = {
            "markers": trial.markers,
            "kinematics": trial.kinematics,
            "EMG": trial.emg,
            "force plates": trial.force_plates,
        }
        if trial.markers is None and trial.kinematics is None:
            raise DataFileError(
                f"trial {trial.name} names neither markers nor kinematics",
                hint="give the trial a markers: (TRC or C3D) or a kinematics: (.mot) file",
            )
        for kind, name in named.items():
            if name is not None:
                require_input_file(root / name, f"trial {trial.name}'s {kind} file")
    for kind, name in (("rest EMG", session.emg.rest), ("MVC EMG", session.emg.mvc)):
        if name is not None:
            require_input_file(root / name, f"the session's {kind} file")
    if session.truth is not None:
        path = root / session.truth
        require_input_file(path, "the session's truth file")
        try:
            truth = json.loads(path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise DataFileError(
                f"the truth file {path} is not JSON: {error}",
                hint="write it again with `exobench human synth`, or drop truth: from the session",
            ) from None
        missing = [] if isinstance(truth, dict) else ["(a mapping)"]
        if not missing:
            if not isinstance(truth.get("gains_Nm_per_V"), dict):
                missing.append("gains_Nm_per_V")
            trials = truth.get("trials")
            for trial in session.trials:
                if not trial.device:
                    continue
                entry = trials.get(trial.name) if isinstance(trials, dict) else None
                lacking = [
                    k for k in TRUTH_TRIAL_KEYS if not isinstance(entry, dict) or k not in entry
                ]
                missing += [f"trials.{trial.name}.{k}" for k in lacking]
        if missing:
            raise DataFileError(
                f"the truth file {path} lacks {', '.join(missing)}",
                hint="write it again with `exobench human synth`, or drop truth: from the session",
            )
        _check_truth_series(path, truth, session)


def _check_truth_series(path: Path, truth: dict[str, Any], session: HumanSessionConfig) -> None:
    """Each device trial's truth holds finite series of one length."""
    for trial in session.trials:
        if not trial.device:
            continue
        entry = truth["trials"][trial.name]
        lengths = set()
        for key in TRUTH_TRIAL_KEYS:
            try:
                series = np.asarray(entry[key], dtype=float)
            except (TypeError, ValueError):
                series = np.full(0, np.nan)
            if series.ndim != 1 or series.size < 2 or not np.all(np.isfinite(series)):
                raise DataFileError(
                    f"the truth file {path}: trials.{trial.name}.{key} is not a series of "
                    "finite numbers",
                    hint="write it again with `exobench human synth`, or drop truth: from the "
                    "session",
                )
            lengths.add(series.size)
        if len(lengths) > 1:
            raise DataFileError(
                f"the truth file {path}: the series of trials.{trial.name} differ in length "
                f"({', '.join(str(n) for n in sorted(lengths))})",
                hint="write it again with `exobench human synth`, or drop truth: from the session",
            )
