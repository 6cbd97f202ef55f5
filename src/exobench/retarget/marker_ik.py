"""Marker inverse kinematics on the morphed robot, frame by frame (damped Gauss–Newton).

Each frame minimizes ``Σ_j |p_j(q) − m_j|²`` over the configuration ``q`` (base pose and joint
angles) from the previous frame's solution, with the joints kept inside their limits (each
step is clipped to the box, an active-set projection) and a Levenberg damping ``μ`` that also
keeps unobserved joints where they were. Missing markers (NaN) drop out of their frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.retarget.morphed_model import MorphedModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MarkerFit:
    """The fit of a marker trajectory.

    Attributes:
        q: (frames x nq) configurations.
        residuals_m: (frames x markers) distance of each fitted marker to the measured one
            [m] (NaN where the marker is missing).
    """

    q: FloatArray
    residuals_m: FloatArray


def _clip_joints(model: pin.Model, q: FloatArray) -> FloatArray:
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    q = q.copy()
    q[7:] = np.clip(q[7:], lower[7:], upper[7:])
    return q


MAX_HALVINGS = 6
"""How often `fit_frame` halves a step that does not lower the markers' error."""


def fit_frame(
    morphed: MorphedModel,
    targets: FloatArray,
    q0: FloatArray,
    iterations: int = 8,
    damping: float = 1e-4,
    tolerance_m: float = 1e-6,
) -> FloatArray:
    """The configuration that puts the morphed robot's markers on ``targets``.

    Args:
        morphed: The morphed robot.
        targets: (markers x 3) measured positions [m]; NaN rows are left out.
        q0: Starting configuration.
        iterations: Gauss–Newton steps at most.
        damping: Levenberg damping ``μ`` [m²/rad²].
        tolerance_m: Stop when the step moves no marker more than this [m].

    Returns:
        The fitted configuration.
    """
    model = morphed.model
    seen_rows = np.flatnonzero(np.all(np.isfinite(targets), axis=1))
    # Every marker seen (the usual frame): a plain slice, which copies nothing per step.
    seen = slice(None) if seen_rows.size == targets.shape[0] else seen_rows
    goal = targets[seen]
    q = _clip_joints(model, q0)
    diagonal = np.arange(model.nv)
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    positions, jacobians = morphed.marker_jacobians(q)
    for _ in range(iterations):
        error = (goal - positions[seen]).reshape(-1)
        jacobian = jacobians[seen].reshape(-1, model.nv)
        # Joints at a limit and pushed outwards are held (active set), the rest move.
        gradient = jacobian.T @ error
        joints = q[7:]
        held = ((joints <= lower + 1e-9) & (gradient[6:] < 0)) | (
            (joints >= upper - 1e-9) & (gradient[6:] > 0)
        )
        normal = jacobian.T @ jacobian
        normal[diagonal, diagonal] += damping
        step = np.zeros(model.nv)
        if held.any():
            free = np.concatenate([np.ones(6, dtype=bool), ~held])
            step[free] = np.linalg.solve(normal[np.ix_(free, free)], gradient[free])
        else:
            step = np.linalg.solve(normal, gradient)
        if np.max(np.abs(jacobian @ step)) < tolerance_m:
            return _clip_joints(model, pin.integrate(model, q, step))
        # Far from the markers (a robot much smaller than the person, arms the other way) a
        # full step can overshoot: it is halved until it lowers the error, or the fit stops.
        cost = float(error @ error)
        for _ in range(MAX_HALVINGS + 1):
            trial = _clip_joints(model, pin.integrate(model, q, step))
            trial_positions, trial_jacobians = morphed.marker_jacobians(trial)
            trial_error = goal - trial_positions[seen]
            if float(np.sum(trial_error**2)) < cost:
                break
            step = step / 2.0
        else:
            return q
        q, positions, jacobians = trial, trial_positions, trial_jacobians
    return q


def fit_markers(
    morphed: MorphedModel, markers: FloatArray, q0: FloatArray, iterations: int = 8
) -> MarkerFit:
    """Fit every frame of a marker trajectory, each from the previous frame's solution.

    Args:
        morphed: The morphed robot.
        markers: (frames x markers x 3) measured positions [m], in the order of
            ``morphed.sites``.
        q0: Configuration to start the first frame from.
        iterations: Gauss–Newton steps per frame at most.

    Returns:
        The configurations and the residuals.
    """
    q = q0
    solutions = np.zeros((markers.shape[0], morphed.model.nq))
    residuals = np.full(markers.shape[:2], np.nan)
    for t in range(markers.shape[0]):
        q = fit_frame(morphed, markers[t], q, iterations)
        solutions[t] = q
        fitted = morphed.marker_positions(q)
        residuals[t] = np.linalg.norm(fitted - markers[t], axis=1)
    return MarkerFit(solutions, residuals)
