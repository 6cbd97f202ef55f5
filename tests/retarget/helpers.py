"""A known robot motion on a copy of JVRC-1 stretched by known scales, and its markers."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from exobench.motion.lift import lift_trajectory
from exobench.retarget.landmarks import robot_landmarks
from exobench.retarget.morphed_model import MorphedModel, Morphing, marker_sites, nominal_offsets
from exobench.retarget.segments import robot_segments
from exobench.robot.model import load_robot_model

_JVRC1 = load_robot_model()
JVRC1_LANDMARKS = robot_landmarks(_JVRC1)
"""JVRC-1's built-in landmarks (its description's)."""
JVRC1_SEGMENTS = robot_segments(_JVRC1)
"""JVRC-1's morphing segments (its description's)."""

TRUE_SCALES = {"thigh": 1.08, "shank": 1.08, "trunk": 0.95}
HAND = ("INDEX", "LITTLE", "THUMB")


def known_motion(robot, frames: int = 100):
    """The built-in lift with the base moving and turning (frames x nq)."""
    positions = lift_trajectory(robot).positions_rad
    picks = np.linspace(0, positions.shape[0] - 1, frames).round().astype(int)
    q = np.zeros((frames, robot.pinocchio.nq))
    for t, k in enumerate(picks):
        s = t / (frames - 1)
        rpy = np.array([0.05 * np.sin(2 * np.pi * s), 0.1 * s, 0.3 * np.sin(np.pi * s)])
        q[t, :3] = [0.1 * s, 0.05 * np.sin(np.pi * s), 0.8]
        q[t, 3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(rpy)).coeffs()
        q[t, 7:] = positions[k]
    return q


def stretched_markers(robot, q, scales=None):
    """Markers at the landmarks of a JVRC-1 stretched by ``scales``, following ``q``."""
    model = robot.pinocchio
    sites = marker_sites(model, JVRC1_LANDMARKS, JVRC1_SEGMENTS)
    full = {s.name: 1.0 for s in JVRC1_SEGMENTS} | (scales or TRUE_SCALES)
    truth = Morphing(full, nominal_offsets(sites, JVRC1_LANDMARKS, JVRC1_SEGMENTS, full))
    stretched = MorphedModel(model, JVRC1_SEGMENTS, sites, truth)
    return sites, np.array([stretched.marker_positions(q_t) for q_t in q])


def observed_joints(robot):
    """Joints some marker sees (the hands carry none)."""
    return [i for i, n in enumerate(robot.joint_names) if not any(h in n for h in HAND)]
