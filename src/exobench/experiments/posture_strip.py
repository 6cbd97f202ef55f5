"""A strip of postures like the thesis's Fig. 5.4, picked from a run and rendered side by side."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from exobench.experiments.posture_recorder import RecordedPosture
from exobench.motion.path import JointPath
from exobench.sim.plant import MujocoPlant
from exobench.sim.snapshot import (
    PendingSnapshot,
    SnapshotResult,
    scene_xml,
    start_snapshot,
    view_scale,
)


def start_strip(plant: MujocoPlant, chosen: list[RecordedPosture], path: Path) -> PendingSnapshot:
    """Start rendering postures side by side, seen from the robot's right; return at once."""
    return start_snapshot(
        scene_xml(plant.scene.spec),
        np.array([p.qpos for p in chosen]),
        path,
        width=320,
        height=420,
        azimuth_deg=90.0,
        elevation_deg=-10.0,
        distance_m=2.6,
        lookat_m=(0.0, 0.0, 0.65),
        scale=view_scale(plant.scene.robot),
    )


def render_strip(plant: MujocoPlant, chosen: list[RecordedPosture], path: Path) -> SnapshotResult:
    """Render postures side by side, seen from the robot's right, and wait for the picture."""
    return start_strip(plant, chosen, path).result()


def strip_postures(
    postures: list[RecordedPosture], lift_end_x: float, path: JointPath
) -> list[RecordedPosture]:
    """Postures for a strip like the thesis's Fig. 5.4: start, lift, top, lowering, end."""
    marks = [0.0, 0.35 * lift_end_x, 0.7 * lift_end_x, lift_end_x]
    if path.phases:
        hold_end = path.phases[1][2]
        marks += [hold_end + f * (1.0 - hold_end) for f in (0.35, 0.7, 1.0)]
    chosen: list[RecordedPosture] = []
    for mark in marks:
        found = next((p for p in postures if p.x >= mark - 1e-6), None)
        if found is not None and (not chosen or found.time_s > chosen[-1].time_s):
            chosen.append(found)
    return chosen or postures[:1]
