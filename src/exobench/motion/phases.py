"""Phases of a motion along a path: lift, hold and lower, from the path parameter over time."""

from __future__ import annotations

import numpy as np

MOVING = 0.005
"""``x`` beyond which the robot counts as moving along the path [-]."""


def find_phases(
    times: np.ndarray, x: np.ndarray, lift_end_x: float, hold_end_x: float | None
) -> dict[str, tuple[float, float]]:
    """Lift, hold and lower from the path parameter of step 1.

    Lift: from leaving ``x = 0`` to reaching the lift's end; hold: until the lowering starts
    (past the hold's end in a sequence, or ``x`` decreasing on a lift-only path); lower: until
    the path's end (or back at the start), else the end of the run.
    """
    phases: dict[str, tuple[float, float]] = {}
    moving = np.flatnonzero(x > MOVING)
    top = np.flatnonzero(x >= lift_end_x - MOVING)
    if not moving.size or not top.size:
        return phases
    t_start, t_top = float(times[moving[0]]), float(times[top[0]])
    phases["lift"] = (t_start, t_top)
    after = top[0]
    if hold_end_x is not None:
        lowering = np.flatnonzero((x > hold_end_x + MOVING) & (np.arange(x.size) >= after))
        done = np.flatnonzero(x >= 1.0 - MOVING)
    else:
        peak = np.maximum.accumulate(x)
        lowering = np.flatnonzero((peak - x > MOVING) & (np.arange(x.size) >= after))
        done = np.flatnonzero((x <= MOVING) & (np.arange(x.size) > after))
    if not lowering.size:
        phases["hold"] = (t_top, float(times[-1]))
        return phases
    t_lower = float(times[lowering[0]])
    phases["hold"] = (t_top, t_lower)
    ends = done[done >= lowering[0]]
    phases["lower"] = (t_lower, float(times[ends[0]]) if ends.size else float(times[-1]))
    return phases
