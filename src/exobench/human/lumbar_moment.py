"""The kinematic side of each trial: angles and the L5/S1 moment, by exobench or by OpenSim."""

from __future__ import annotations

import contextlib
import tempfile
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import ConfigError, DataFileError, ForcePlateMismatchError
from exobench.human.body import LUMBAR_FLEXION, HumanModel, with_load_and_device
from exobench.human.dynamics import lumbar_moment_bottom_up, lumbar_moment_top_down
from exobench.human.inverse_kinematics import solve_ik
from exobench.human.kinematics_filter import JointKinematics, smooth_and_differentiate
from exobench.human.opensim_backend import opensim_trial
from exobench.human.recordings import read_ground_wrench, read_markers
from exobench.human.session import HumanSessionConfig, TrialConfig, worn_device
from exobench.human.trial_plausibility import (
    check_markers_move,
    check_plates_carry_body,
    check_upright,
)
from exobench.io.file_context import naming_file
from exobench.io.marker_data import MarkerData
from exobench.io.marker_gaps import fill_marker_gaps
from exobench.io.opensim_table import read_motion
from exobench.io.warnings import DataFileWarning

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TrialMoment:
    """One trial's kinematic side.

    Attributes:
        times_s: (frames,) time [s].
        tau_dyn_Nm: (frames,) L5/S1 extension moment, top-down [N·m].
        tau_dyn_bottom_up_Nm: (frames,) the same from the force plates, or None.
        marker_rms_m: RMS marker error of the IK, or None when angles were read.
        gaps_filled: Marker gaps filled.
        gaps_left: Marker gaps too long to fill.
        trunk_flexion_rad: (frames,) pelvis tilt plus lumbar flexion [rad].
    """

    times_s: FloatArray
    tau_dyn_Nm: FloatArray
    tau_dyn_bottom_up_Nm: FloatArray | None
    marker_rms_m: float | None
    gaps_filled: int
    gaps_left: int
    trunk_flexion_rad: FloatArray


def _filled_markers(
    trial: TrialConfig, root: Path, session: HumanSessionConfig, names: tuple[str, ...] | None
) -> tuple[MarkerData, int, int]:
    """The trial's markers (only `names` when given), short gaps filled."""
    if trial.markers is None:
        raise DataFileError(
            f"trial {trial.name!r} has neither markers nor kinematics",
            hint="give the trial a markers file (TRC/C3D) or a kinematics .mot",
        )
    path = root / trial.markers
    markers = read_markers(path)
    check_markers_move(path, markers)
    check_upright(path, markers)
    with naming_file(path):
        filled = fill_marker_gaps(
            markers if names is None else markers.select(names), session.marker_gap_max_s
        )
    return filled.markers, len(filled.filled), len(filled.unfilled)


def _check_cutoff(session: HumanSessionConfig, rate_hz: float, name: str) -> None:
    """The angles' low-pass fits the recording's rate (found before the inverse kinematics)."""
    if session.kinematics_cutoff_hz >= rate_hz / 2.0:
        raise ConfigError(
            f"kinematics_cutoff_hz {session.kinematics_cutoff_hz:g} Hz is not below half of "
            f"{name}'s frame rate ({rate_hz:g} Hz)",
            hint="lower kinematics_cutoff_hz in the session (6 Hz is usual for lifting)",
        )


def _kinematics(
    human: HumanModel, trial: TrialConfig, root: Path, session: HumanSessionConfig
) -> tuple[JointKinematics, float | None, int, int]:
    if trial.kinematics is not None:
        table = read_motion(root / trial.kinematics)
        _check_cutoff(session, 1.0 / float(np.median(np.diff(table.times_s))), trial.kinematics)
        with naming_file(root / trial.kinematics):
            q = np.column_stack([table.column(name) for name in human.coordinate_names])
        kinematics = smooth_and_differentiate(table.times_s, q, session.kinematics_cutoff_hz)
        return kinematics, None, 0, 0
    markers, filled, left = _filled_markers(trial, root, session, human.markers)
    _check_cutoff(session, markers.rate_hz, str(trial.markers))
    ik = solve_ik(human, markers)
    with naming_file(root / str(trial.markers)):
        kinematics = smooth_and_differentiate(ik.times_s, ik.q, session.kinematics_cutoff_hz)
    return kinematics, ik.rms_m, filled, left


def exobench_moment(
    human: HumanModel,
    trial: TrialConfig,
    root: Path,
    session: HumanSessionConfig,
    say: Callable[[str], None],
) -> TrialMoment:
    """IK (or the trial's angles), smoothing, and Pinocchio's inverse dynamics (Eq. 2.2)."""
    say(f"{trial.name}: kinematics")
    kinematics, rms, filled, left = _kinematics(human, trial, root, session)
    device = worn_device(session, trial)
    model = with_load_and_device(human, trial.load_kg, device)
    say(f"{trial.name}: inverse dynamics")
    bottom_up = None
    if trial.force_plates is not None:
        plates = root / trial.force_plates
        try:
            wrench = read_ground_wrench(plates, kinematics.times_s)
            carried = f"the subject ({session.subject.mass_kg:g} kg), the load "
            carried += f"({trial.load_kg:g} kg)"
            carried += f" and the device ({device.mass_kg:g} kg)" if device is not None else ""
            check_plates_carry_body(plates, wrench.force_N, model.total_mass_kg(), carried)
        except ForcePlateMismatchError as error:
            if session.force_plate_mismatch == "error":
                raise
            warnings.warn(
                f"trial {trial.name}: {error.message}; analysed without its force plates",
                DataFileWarning,
                stacklevel=2,
            )
        else:
            bottom_up = lumbar_moment_bottom_up(model, kinematics, wrench)
    names = human.coordinate_names
    return TrialMoment(
        times_s=kinematics.times_s,
        tau_dyn_Nm=lumbar_moment_top_down(model, kinematics),
        tau_dyn_bottom_up_Nm=bottom_up,
        marker_rms_m=rms,
        gaps_filled=filled,
        gaps_left=left,
        trunk_flexion_rad=kinematics.q[:, names.index("pelvis_tilt")]
        + kinematics.q[:, names.index(LUMBAR_FLEXION)],
    )


def opensim_moment(
    human: HumanModel, trial: TrialConfig, root: Path, session: HumanSessionConfig, workdir: Path
) -> TrialMoment:
    """OpenSim's IK and ID tools on the trial, in a folder of ``workdir``."""
    table = None
    markers = None
    filled = left = 0
    if trial.kinematics is not None:
        table = read_motion(root / trial.kinematics)
    else:
        markers, filled, left = _filled_markers(trial, root, session, None)
    folder = workdir / trial.name
    folder.mkdir()
    result = opensim_trial(human, trial, session, root, markers, table, folder)
    return TrialMoment(
        times_s=result.times_s,
        tau_dyn_Nm=result.tau_dyn_Nm,
        tau_dyn_bottom_up_Nm=None,
        marker_rms_m=result.marker_rms_m,
        gaps_filled=filled,
        gaps_left=left,
        trunk_flexion_rad=result.trunk_flexion_rad,
    )


def session_moments(
    human: HumanModel, session: HumanSessionConfig, root: Path, say: Callable[[str], None]
) -> dict[str, TrialMoment]:
    """The kinematic side of every trial, by the session's backend.

    Args:
        human: The subject's model.
        session: The validated session.
        root: The folder the session's paths are relative to.
        say: Called with a line of text at each stage.

    Returns:
        Each trial's moment, by trial name.
    """
    moments: dict[str, TrialMoment] = {}
    # OpenSim's tools work on files: a scratch folder for them, gone when the stage ends.
    scratch_folder = (
        tempfile.TemporaryDirectory(prefix="exobench-opensim-")
        if session.opensim is not None
        else contextlib.nullcontext("")
    )
    with scratch_folder as scratch:
        for trial in session.trials:
            if session.opensim is not None:
                say(f"{trial.name}: OpenSim inverse kinematics and dynamics")
                moments[trial.name] = opensim_moment(human, trial, root, session, Path(scratch))
            else:
                moments[trial.name] = exobench_moment(human, trial, root, session, say)
    return moments
