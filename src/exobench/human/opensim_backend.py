"""One trial's lumbar moment by OpenSim's IK and ID (the session's `opensim:` section).

The model is the session's `.osim` or the subject's exobench model exported; the trial's load
(half in each hand body) and the worn device are welded to it as point masses, as exobench's own
inverse dynamics has them (METHOD.md Ch. 2.2); OpenSim's IK fits the markers, its ID (with its
own low-pass of the coordinates at the session's cut-off) gives the lumbar moment. The waist
angle for the supported window is the sum of the configured coordinates, smoothed as exobench
smooths its own.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import HumanModelError
from exobench.human.body import HumanModel, HumanPointMass, load_and_device_masses
from exobench.human.kinematics_filter import smooth_and_differentiate
from exobench.human.opensim_model import add_point_masses, load_osim, write_osim
from exobench.human.opensim_tools import run_opensim_id, run_opensim_ik
from exobench.human.session import HumanSessionConfig, TrialConfig, worn_device
from exobench.io.marker_data import MarkerData
from exobench.io.opensim_table import OpenSimTable


@dataclass(frozen=True)
class OpenSimTrial:
    """What OpenSim found in one trial.

    Attributes:
        times_s: (frames,) time [s].
        trunk_flexion_rad: (frames,) the waist angle [rad].
        tau_dyn_Nm: (frames,) L5/S1 extension moment [N·m].
        marker_rms_m: OpenSim's IK marker RMS over the trial [m], or None when angles were read.
        model_path: The `.osim` the tools ran on (load and device included).
    """

    times_s: NDArray[np.float64]
    trunk_flexion_rad: NDArray[np.float64]
    tau_dyn_Nm: NDArray[np.float64]
    marker_rms_m: float | None
    model_path: Path


def trial_point_masses(
    human: HumanModel, trial: TrialConfig, session: HumanSessionConfig
) -> list[HumanPointMass]:
    """The load (half in each hand body) and the device, named as the OpenSim bodies.

    On the exported model these are exobench's own (`load_and_device_masses`); a model of your
    own gets the load on its `load_bodies`, at `load_offset_m` (its bodies' origins by default).
    """
    settings = session.opensim
    if settings is None:
        raise HumanModelError("the session has no opensim section")
    masses = load_and_device_masses(human, trial.load_kg, worn_device(session, trial))
    if settings.load_offset_m is not None:
        offset = settings.load_offset_m
    elif settings.model is None:
        offset = masses[0].offset_m  # the exported model's grip
    else:
        offset = (0.0, 0.0, 0.0)
    loads = [
        replace(mass, segment=body, offset_m=offset)
        for mass, body in zip(masses[:2], settings.load_bodies, strict=True)
    ]
    return loads + masses[2:]


def opensim_trial(
    human: HumanModel,
    trial: TrialConfig,
    session: HumanSessionConfig,
    root: Path,
    markers: MarkerData | None,
    kinematics: OpenSimTable | None,
    workdir: Path,
) -> OpenSimTrial:
    """Run OpenSim's IK (on `markers`) or take `kinematics`, then its ID, for one trial.

    Args:
        human: The subject's exobench model (exported when the session names no `.osim`).
        trial: The trial.
        session: The session (its `opensim` section set).
        root: The folder the session's paths are relative to.
        markers: Gap-filled markers, or None when `kinematics` gives the coordinates.
        kinematics: The trial's coordinates (a `.mot`), or None.
        workdir: An empty folder for OpenSim's files.

    Raises:
        OptionalDependencyError: OpenSim is not installed.
        OpenSimError: A tool failed.
        DataFileError: The result lacks a configured coordinate.
    """
    settings = session.opensim
    if settings is None:
        raise HumanModelError("the session has no opensim section")
    base = (
        root / settings.model
        if settings.model is not None
        else write_osim(human, workdir / "subject.osim")
    )
    model = add_point_masses(load_osim(base), trial_point_masses(human, trial, session))
    model_path = workdir / f"{trial.name}.osim"
    model.printToXML(str(model_path))
    rms: float | None = None
    if markers is not None:
        ik = run_opensim_ik(model_path, markers, workdir, settings.ik_accuracy)
        times, names, q, rms = ik.times_s, ik.coordinate_names, ik.q, ik.rms_m
    elif kinematics is not None:
        times, names, q = kinematics.times_s, kinematics.columns, kinematics.values
    else:
        raise HumanModelError(f"trial {trial.name!r} has neither markers nor kinematics")
    forces = run_opensim_id(model_path, times, names, q, workdir, session.kinematics_cutoff_hz)
    tau = settings.extension_sign * forces.column(f"{settings.lumbar_coordinate}_moment")
    table = OpenSimTable("q", tuple(names), times, q, {})
    trunk = np.column_stack([table.column(name) for name in settings.trunk_angle_coordinates])
    smoothed = smooth_and_differentiate(times, trunk, session.kinematics_cutoff_hz)
    flexion = smoothed.q.sum(axis=1)
    if len(forces.times_s) != len(times):
        tau = np.interp(times, forces.times_s, tau)
    return OpenSimTrial(times, flexion, np.asarray(tau, dtype=float), rms, model_path)
