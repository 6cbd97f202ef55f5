"""`render_contacts`: the simulated robot at one reading, its true and estimated contacts drawn.

The scene's MJCF with markers added to the world (they touch nothing): for each probe its point
(a black sphere) and its line of action (a black capsule along the force), for each estimated
contact its point and line in red. Rendered offscreen by the snapshot worker, as the other
commands' snapshots are.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.estimation.contact.contact_estimator import ContactEstimate
from exobench.experiments.contact_run import ProbeTruth
from exobench.sim.snapshot import SnapshotResult, render_snapshot, scene_xml

FloatArray = NDArray[np.float64]

TRUE_RGBA = (0.05, 0.05, 0.05, 1.0)
ESTIMATED_RGBA = (0.85, 0.1, 0.1, 0.8)
MARKER_RADIUS_M = 0.025
LINE_RADIUS_M = 0.008
LINE_HALF_LENGTH_M = 0.25


def _mark(
    body: mujoco.MjsBody, point: FloatArray, force: FloatArray, rgba: tuple[float, ...]
) -> None:
    """A sphere at the point and a thin capsule along the force's line through it."""
    sphere = body.add_geom()
    sphere.type = mujoco.mjtGeom.mjGEOM_SPHERE
    sphere.size = [MARKER_RADIUS_M, 0.0, 0.0]
    sphere.pos = point
    magnitude = float(np.linalg.norm(force))
    markers = [sphere]
    if magnitude > 1e-9:
        direction = force / magnitude
        line = body.add_geom()
        line.type = mujoco.mjtGeom.mjGEOM_CAPSULE
        line.size = [LINE_RADIUS_M, 0.0, 0.0]
        line.fromto = np.concatenate(
            [point - LINE_HALF_LENGTH_M * direction, point + LINE_HALF_LENGTH_M * direction]
        )
        markers.append(line)
    for geom in markers:
        geom.rgba = rgba
        geom.contype = 0
        geom.conaffinity = 0


def render_contacts(
    path: Path,
    spec: mujoco.MjSpec,
    qpos: FloatArray,
    estimate: ContactEstimate,
    truths: list[ProbeTruth],
    k: int,
    world_offset: FloatArray,
    on_N: float,
) -> SnapshotResult:
    """Render the robot at reading ``k`` with the probes pressing then and the contacts found.

    Args:
        path: The PNG to write.
        spec: The scene's MuJoCo spec (copied, not changed).
        qpos: The simulator's configuration at the reading.
        estimate: The estimate at the reading.
        truths: The probes' truth (the estimator's world).
        k: The reading's index.
        world_offset: The simulator's world less the estimator's [m].
        on_N: Force above which a probe counts as pressing [N].

    Returns:
        Where the picture went, or why it was skipped (no GL backend).
    """
    # A new spec from the scene's MJCF: the compiled scene's own spec stays as it is.
    marked = mujoco.MjSpec.from_string(scene_xml(spec))
    world = marked.worldbody
    points = []
    for truth in truths:
        if np.linalg.norm(truth.force_N[k]) > on_N:
            point = truth.point_m[k] + world_offset
            _mark(world, point, truth.force_N[k], TRUE_RGBA)
            points.append(point)
    for contact in estimate.contacts:
        point = contact.point_m + world_offset
        _mark(world, point, contact.force_N, ESTIMATED_RGBA)
        points.append(point)
    marked.compile()  # to_xml writes a compiled spec
    centre = np.mean(points, axis=0) if points else qpos[:3]
    return render_snapshot(
        marked.to_xml(),
        qpos,
        path,
        azimuth_deg=210.0,
        elevation_deg=-10.0,
        distance_m=2.2,
        lookat_m=(float(centre[0]), float(centre[1]), float(centre[2])),
    )
