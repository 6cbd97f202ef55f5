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

import mujoco
import numpy as np
from numpy.typing import NDArray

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


def render_snapshot(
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
    timeout_s: float = 120.0,
) -> SnapshotResult:
    """Render the scene in configuration ``qpos`` to a PNG file.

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
        timeout_s: Time allowed per backend [s].

    Returns:
        Where the picture went and which backend drew it, or why it was skipped.
    """
    reasons = []
    with tempfile.TemporaryDirectory(prefix="exobench-snapshot-") as tmp:
        xml_path = Path(tmp) / "scene.xml"
        xml_path.write_text(model_xml, encoding="utf-8")
        qpos_path = Path(tmp) / "qpos.npy"
        np.save(qpos_path, np.asarray(qpos, dtype=float))
        camera = [azimuth_deg, elevation_deg, distance_m, *lookat_m]
        for backend in GL_BACKENDS:
            env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
            command = [
                sys.executable,
                "-m",
                "exobench.sim.snapshot_worker",
                str(xml_path),
                str(qpos_path),
                str(path),
                str(width),
                str(height),
                *(str(c) for c in camera),
            ]
            try:
                done = subprocess.run(
                    command, env=env, capture_output=True, text=True, timeout=timeout_s
                )
            except subprocess.TimeoutExpired:
                reasons.append(f"{backend}: timed out")
                continue
            if done.returncode == 0 and path.is_file():
                return SnapshotResult(path=path, backend=backend)
            last = (done.stderr.strip().splitlines() or ["failed"])[-1]
            reasons.append(f"{backend}: {last}")
    return SnapshotResult(path=None, backend=None, reason="; ".join(reasons))


def scene_xml(spec: mujoco.MjSpec) -> str:
    """The compiled scene as MJCF text, for the snapshot worker."""
    return str(spec.to_xml())
