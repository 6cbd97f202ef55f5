"""OpenSim's inverse kinematics and inverse dynamics, run on files (extra `opensim`).

The tools are run as a user of OpenSim runs them: a marker file (TRC) and a model (`.osim`) for
`InverseKinematicsTool`, the coordinates it wrote for `InverseDynamicsTool` (its own low-pass of
the coordinates, its own spline derivatives, no external loads: the pelvis's residual forces
take the ground's place, so the lumbar moment is the top-down one). `generalized_forces` calls
OpenSim's `InverseDynamicsSolver` on given q, q̇, q̈ instead: the same dynamics without the
tools' filtering, which is what a comparison of the two dynamics engines needs.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.errors import OpenSimError
from exobench.human.opensim_model import import_opensim
from exobench.io.marker_data import MarkerData
from exobench.io.opensim_table import OpenSimTable, read_opensim_table, write_opensim_table
from exobench.io.trc import write_trc


@dataclass(frozen=True)
class OpenSimKinematics:
    """What OpenSim's IK found.

    Attributes:
        times_s: (frames,) time [s].
        coordinate_names: The model's coordinates, in the columns' order.
        q: (frames x coordinates) coordinates [rad or m].
        marker_rms_m: (frames,) RMS marker error of each frame [m] (OpenSim's own report).
    """

    times_s: NDArray[np.float64]
    coordinate_names: tuple[str, ...]
    q: NDArray[np.float64]
    marker_rms_m: NDArray[np.float64]

    @property
    def rms_m(self) -> float:
        """RMS marker error over all frames [m]."""
        return float(np.sqrt(np.nanmean(self.marker_rms_m**2)))


@contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Send C++ standard output to /dev/null (the tools print the model's summary there)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _run(tool: Any, what: str) -> None:
    try:
        with _quiet_stdout():
            ok = tool.run()
    except RuntimeError as error:
        lines = str(error).strip().splitlines()
        raise OpenSimError(
            f"OpenSim {what} failed: {lines[0] if lines else 'no message'}",
            hint="rerun with the OpenSim log at info level to see its messages",
        ) from None
    if ok is False:
        raise OpenSimError(f"OpenSim {what} reported a failure")


def run_opensim_ik(
    model_path: Path,
    markers: MarkerData,
    workdir: Path,
    accuracy: float = 1e-5,
) -> OpenSimKinematics:
    """Run OpenSim's `InverseKinematicsTool` on `markers` (every marker of the model, weight 1).

    Args:
        model_path: The `.osim` model (its markers are matched to `markers` by name; markers
            that it does not have are left out).
        markers: The marker trajectories (NaN: missing, left out of that frame).
        workdir: Where the tool's files go.
        accuracy: The solver's accuracy.

    Raises:
        OpenSimError: The tool failed or wrote nothing.
    """
    osim = import_opensim()
    # Keep the model referenced: its marker set dies with it.
    model = osim.Model(str(model_path))
    marker_set = model.getMarkerSet()
    in_model = {marker_set.get(i).getName() for i in range(marker_set.getSize())}
    used = [name for name in markers.names if name in in_model]
    if len(used) < 3:
        raise OpenSimError(
            f"only {len(used)} of the recording's markers are in the OpenSim model",
            hint="name the model's markers as the recording's (TRC/C3D labels)",
        )
    markers = markers.select(used)
    trc = workdir / "markers.trc"
    # OpenSim drops trailing empty cells of a row: a missing last marker must read "NaN".
    write_trc(trc, markers, missing="NaN")
    output = workdir / "ik.mot"
    tool = osim.InverseKinematicsTool()
    tool.set_model_file(str(model_path))
    tool.setMarkerDataFileName(str(trc))
    tool.setStartTime(float(markers.times_s[0]))
    tool.setEndTime(float(markers.times_s[-1]))
    tool.setOutputMotionFileName(str(output))
    tool.set_results_directory(str(workdir))
    tool.set_report_errors(True)
    tool.set_accuracy(accuracy)
    tasks = tool.getIKTaskSet()
    for name in markers.names:
        task = osim.IKMarkerTask()
        task.setName(name)
        task.setApply(True)
        task.setWeight(1.0)
        tasks.cloneAndAppend(task)
    _run(tool, "inverse kinematics")
    if not output.is_file():
        raise OpenSimError("OpenSim inverse kinematics wrote no motion file")
    motion = read_opensim_table(output)
    errors = read_opensim_table(workdir / "_ik_marker_errors.sto")
    return OpenSimKinematics(
        motion.times_s, motion.columns, motion.values, errors.column("marker_error_RMS")
    )


def run_opensim_id(
    model_path: Path,
    times_s: NDArray[np.float64],
    coordinate_names: tuple[str, ...] | list[str],
    q: NDArray[np.float64],
    workdir: Path,
    cutoff_hz: float | None,
) -> OpenSimTable:
    """Run OpenSim's `InverseDynamicsTool` on a motion (no external loads).

    Args:
        model_path: The `.osim` model.
        times_s: (frames,) time [s].
        coordinate_names: The coordinates of `q`'s columns.
        q: (frames x coordinates) coordinates [rad or m].
        workdir: Where the tool's files go.
        cutoff_hz: The tool's low-pass of the coordinates [Hz], or None for none.

    Returns:
        The generalized forces (columns ``<coordinate>_moment`` or ``<coordinate>_force``).

    Raises:
        OpenSimError: The tool failed or wrote nothing.
    """
    osim = import_opensim()
    motion = workdir / "id_input.mot"
    write_opensim_table(motion, "Coordinates", coordinate_names, times_s, q, in_degrees=True)
    tool = osim.InverseDynamicsTool()
    tool.setModelFileName(str(model_path))
    tool.setCoordinatesFileName(str(motion))
    tool.setLowpassCutoffFrequency(-1.0 if cutoff_hz is None else float(cutoff_hz))
    tool.setStartTime(float(times_s[0]))
    tool.setEndTime(float(times_s[-1]))
    tool.setResultsDir(str(workdir))
    tool.setOutputGenForceFileName("id.sto")
    excluded = osim.ArrayStr()
    excluded.append("Muscles")
    tool.setExcludedForces(excluded)
    _run(tool, "inverse dynamics")
    output = workdir / "id.sto"
    if not output.is_file():
        raise OpenSimError("OpenSim inverse dynamics wrote no generalized forces")
    return read_opensim_table(output)


def generalized_forces(
    osim_model: Any,
    coordinate_names: tuple[str, ...] | list[str],
    q: NDArray[np.float64],
    qd: NDArray[np.float64],
    qdd: NDArray[np.float64],
) -> NDArray[np.float64]:
    """OpenSim's inverse dynamics at given q, q̇, q̈ (no filtering, no external loads).

    Args:
        osim_model: A loaded OpenSim model.
        coordinate_names: The coordinates of the columns of q, q̇, q̈ (all of the model's).
        q: (frames x coordinates) [rad or m].
        qd: (frames x coordinates) [rad/s or m/s].
        qdd: (frames x coordinates) [rad/s² or m/s²].

    Returns:
        (frames x coordinates) generalized forces [N·m or N], in the columns' order.
    """
    osim = import_opensim()
    state = osim_model.initSystem()
    coordinates = osim_model.getCoordinateSet()
    order = [coordinates.get(name) for name in coordinate_names]
    # The solver's q̈ and result are in the mobilities' order, not the coordinate set's: find
    # each coordinate's mobility by setting its speed alone.
    indices = []
    for coordinate in order:
        state.updU().setToZero()
        coordinate.setSpeedValue(state, 1.0)
        indices.append(int(np.argmax(np.abs(state.getU().to_numpy()))))
    solver = osim.InverseDynamicsSolver(osim_model)
    result = np.zeros_like(q)
    for frame in range(q.shape[0]):
        for k, coordinate in enumerate(order):
            coordinate.setValue(state, float(q[frame, k]), False)
            coordinate.setSpeedValue(state, float(qd[frame, k]))
        osim_model.realizeVelocity(state)
        accelerations = osim.Vector(state.getNU(), 0.0)
        for index, value in zip(indices, qdd[frame], strict=True):
            accelerations.set(index, float(value))
        forces = solver.solve(state, accelerations)
        result[frame] = forces.to_numpy()[indices]
    return result
