"""Offscreen snapshots of the scene: EGL, else OSMesa, else skipped with the reason.

MuJoCo and PyOpenGL choose their GL backend once per process, so each backend is tried in a
child process (`exobench.sim.snapshot_worker`); a missing or broken GL never takes the run down.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.robot.model import RobotModel

GL_BACKENDS = ("egl", "osmesa")


@dataclass(frozen=True)
class SnapshotResult:
    """What became of a snapshot.

    Attributes:
        path: The PNG, or None when skipped.
        backend: The GL backend that rendered it (``egl``/``osmesa``), or None.
        reason: Why it was skipped (empty when rendered).
    """

    path: Path | None
    backend: str | None
    reason: str = ""


class PendingSnapshot:
    """A snapshot being rendered in a child process while the caller goes on.

    Started by `start_snapshot`; `result` waits for it (and tries the next GL backend where
    one fails). The scene and configurations live in a temporary folder until then.
    """

    def __init__(
        self, model_xml: str, qpos: NDArray[np.float64], path: Path, arguments: list[str]
    ) -> None:
        self._folder = tempfile.TemporaryDirectory(prefix="exobench-snapshot-")
        xml_path = Path(self._folder.name) / "scene.xml"
        xml_path.write_text(model_xml, encoding="utf-8")
        qpos_path = Path(self._folder.name) / "qpos.npy"
        np.save(qpos_path, np.asarray(qpos, dtype=float))
        self.path = path
        self._command = [
            sys.executable,
            "-m",
            "exobench.sim.snapshot_worker",
            str(xml_path),
            str(qpos_path),
            str(path),
            *arguments,
        ]
        self._backends = list(GL_BACKENDS)
        self._reasons: list[str] = []
        self._process: subprocess.Popen[str] | None = None
        self._start_next()

    def _start_next(self) -> None:
        backend = self._backends.pop(0)
        env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
        self._backend = backend
        self._process = subprocess.Popen(
            self._command,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )

    def cancel(self) -> None:
        """Stop the render (the caller failed before it needed the picture)."""
        self._backends.clear()
        if self._process is not None:
            self._process.kill()
            self._process.communicate()
            self._process = None
        self._folder.cleanup()

    def result(self, timeout_s: float = 120.0) -> SnapshotResult:
        """Wait for the picture (each backend gets ``timeout_s``); where it went, or why not."""
        try:
            while self._process is not None:
                process = self._process
                try:
                    _, stderr = process.communicate(timeout=timeout_s)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.communicate()
                    self._reasons.append(f"{self._backend}: timed out")
                else:
                    if process.returncode == 0 and self.path.is_file():
                        self._process = None
                        return SnapshotResult(path=self.path, backend=self._backend)
                    last = (stderr.strip().splitlines() or ["failed"])[-1]
                    self._reasons.append(f"{self._backend}: {last}")
                self._process = None
                if self._backends:
                    self._start_next()
            return SnapshotResult(path=None, backend=None, reason="; ".join(self._reasons))
        finally:
            self.cancel()


def start_snapshot(
    model_xml: str,
    qpos: NDArray[np.float64],
    path: Path,
    *,
    width: int = 640,
    height: int = 480,
    azimuth_deg: float = 135.0,
    elevation_deg: float = -15.0,
    distance_m: float = 2.8,
    lookat_m: tuple[float, float, float] = (0.0, 0.0, 0.75),
    scale: float = 1.0,
) -> PendingSnapshot:
    """Start rendering the scene in configuration ``qpos`` to a PNG file; return at once.

    Args:
        model_xml: The scene as MJCF (``MjSpec.to_xml()``).
        qpos: MuJoCo configuration to show, or one per row for a strip of postures side by
            side (each ``width`` wide).
        path: The PNG to write.
        width: Image width [px].
        height: Image height [px].
        azimuth_deg: Camera azimuth [deg].
        elevation_deg: Camera elevation [deg].
        distance_m: Camera distance from ``lookat_m`` [m].
        lookat_m: Point the camera looks at [m].
        scale: The robot's size against JVRC-1's (`view_scale`): distance and point scale
            with it, so that every robot fills the picture alike [-].

    Returns:
        The render under way; its `PendingSnapshot.result` waits for it.
    """
    camera = [azimuth_deg, elevation_deg, scale * distance_m, *(scale * c for c in lookat_m)]
    arguments = [str(width), str(height), *(str(c) for c in camera)]
    return PendingSnapshot(model_xml, qpos, path, arguments)


JVRC1_FRAME_HEIGHT_M = 1.5887
"""JVRC-1's highest frame above its soles with all joints at zero [m]: the cameras' reference."""


def view_scale(robot: RobotModel) -> float:
    """How large the robot is against JVRC-1: its highest frame above the soles, all joints 0 [-].

    A robot without soles (on a stand) is framed as JVRC-1.
    """
    if set(robot.soles) != {"right", "left"}:
        return 1.0
    data = robot.create_data()
    pin.framesForwardKinematics(
        robot.pinocchio, data, robot.configuration(np.zeros(robot.n_joints))
    )
    soles = np.mean(
        [data.oMf[robot.frame_id(f"{side}_sole")].translation[2] for side in robot.soles]
    )
    top = max(float(placement.translation[2]) for placement in data.oMf)
    return (top - float(soles)) / JVRC1_FRAME_HEIGHT_M


def render_snapshot(
    model_xml: str,
    qpos: NDArray[np.float64],
    path: Path,
    *,
    timeout_s: float = 120.0,
    **view: Any,
) -> SnapshotResult:
    """Render the scene in configuration ``qpos`` to a PNG file and wait for it.

    Args:
        model_xml: The scene as MJCF (``MjSpec.to_xml()``).
        qpos: As `start_snapshot`.
        path: The PNG to write.
        timeout_s: Time allowed per backend [s].
        **view: The image size and camera, as `start_snapshot`.

    Returns:
        Where the picture went and which backend drew it, or why it was skipped.
    """
    return start_snapshot(model_xml, qpos, path, **view).result(timeout_s)


def scene_xml(spec: mujoco.MjSpec) -> str:
    """The compiled scene as MJCF text, for the snapshot worker."""
    return str(spec.to_xml())
