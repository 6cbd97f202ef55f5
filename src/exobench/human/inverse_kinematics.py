"""Inverse kinematics from markers: the configuration that best fits each frame's markers.

Per frame, a weighted least-squares problem as OpenSim's IK solves it,
`min_q Σ_i w_i ‖p_i(q) − m_i‖² + λ ‖q − q_prev‖²`, by damped Gauss–Newton (Levenberg–
Marquardt) with Pinocchio's frame Jacobians, warm-started from the previous frame and kept inside
the joint limits. The small pull towards the previous frame (`λ`) keeps coordinates that the
markers hardly see (an arm's axial rotation) from wandering. Missing markers are left out of
their frame's fit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import HumanModelError
from exobench.human.body import HumanModel, build_human_model
from exobench.io.marker_data import MarkerData


@dataclass(frozen=True)
class IkResult:
    """Joint angles fitted to a trial.

    Attributes:
        times_s: (frames,) time [s].
        q: (frames x nq) configurations [m, rad].
        marker_rms_m: (frames,) root-mean-square marker error of each frame [m].
        marker_max_m: (frames,) largest marker error of each frame [m].
        per_marker_rms_m: Marker name → RMS error over the trial [m].
        markers_used: The markers fitted.
    """

    times_s: NDArray[np.float64]
    q: NDArray[np.float64]
    marker_rms_m: NDArray[np.float64]
    marker_max_m: NDArray[np.float64]
    per_marker_rms_m: dict[str, float]
    markers_used: tuple[str, ...]

    @property
    def rms_m(self) -> float:
        """RMS marker error over all frames and markers [m]."""
        return float(np.sqrt(np.nanmean(self.marker_rms_m**2)))


class MarkerFit:
    """Marker positions and their Jacobian for one model (reused across frames).

    Args:
        human: The model.
        markers: The markers to fit, all frames of `human.model`.
    """

    def __init__(self, human: HumanModel, markers: tuple[str, ...]) -> None:
        self.human = human
        self.model = human.model
        self.data = human.model.createData()
        self.frame_ids = [human.frame_id(name) for name in markers]
        self.markers = markers

    def positions(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """(markers x 3) model marker positions [m]."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return np.array([self.data.oMf[f].translation for f in self.frame_ids])

    def jacobian(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """(3·markers x nv) Jacobian of the stacked marker positions (after `positions`)."""
        pin.computeJointJacobians(self.model, self.data, q)
        return np.vstack(
            [
                pin.getFrameJacobian(self.model, self.data, f, pin.LOCAL_WORLD_ALIGNED)[:3]
                for f in self.frame_ids
            ]
        )


def _initial_pelvis(
    fit: MarkerFit, q: NDArray[np.float64], measured: NDArray[np.float64], seen: NDArray[np.bool_]
) -> NDArray[np.float64]:
    """Place the model's pelvis by matching the pelvis and trunk markers rigidly (Kabsch)."""
    model_points = fit.positions(q)
    use = seen.copy()
    if use.sum() < 3:
        raise HumanModelError("fewer than three markers are seen in the first frame")
    a = model_points[use] - model_points[use].mean(axis=0)
    b = measured[use] - measured[use].mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    rotation = (u @ np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))]) @ vt).T
    # Keep only the yaw: the subject starts roughly upright.
    yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    q = q.copy()
    names = fit.human.coordinate_names
    q[names.index("pelvis_rotation")] = yaw
    moved = fit.positions(q)
    shift = (measured[use] - moved[use]).mean(axis=0)
    for axis, name in enumerate(("pelvis_tx", "pelvis_ty", "pelvis_tz")):
        q[names.index(name)] += shift[axis]
    return q


def solve_frame(
    fit: MarkerFit,
    measured: NDArray[np.float64],
    weights: NDArray[np.float64],
    q0: NDArray[np.float64],
    regularization: float = 1e-4,
    iterations: int = 30,
    tolerance: float = 1e-7,
) -> NDArray[np.float64]:
    """Fit one frame by damped Gauss–Newton inside the joint limits.

    Args:
        fit: The marker model.
        measured: (markers x 3) measured positions [m]; rows with NaN are ignored.
        weights: (markers,) marker weights.
        q0: Starting configuration (the previous frame's solution).
        regularization: λ of the pull towards `q0` [m²/rad²].
        iterations: Most iterations.
        tolerance: Stop when the step is below this [rad or m].
    """
    model = fit.model
    seen = ~np.isnan(measured).any(axis=1)
    w = np.repeat(np.sqrt(weights * seen), 3)
    target = np.nan_to_num(measured).reshape(-1)
    q = q0.copy()
    damping = 1e-6
    low, high = model.lowerPositionLimit, model.upperPositionLimit

    def evaluate(config: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        residual = w * (fit.positions(config).reshape(-1) - target)
        cost = float(residual @ residual + regularization * np.sum((config - q0) ** 2))
        return cost, residual

    current, residual = evaluate(q)
    for _ in range(iterations):
        jac = w[:, None] * fit.jacobian(q)
        hessian = jac.T @ jac + (regularization + damping) * np.eye(model.nv)
        gradient = jac.T @ residual + regularization * (q - q0)
        step = -np.linalg.solve(hessian, gradient)
        candidate = np.clip(q + step, low, high)
        trial, trial_residual = evaluate(candidate)
        if trial <= current:
            q, current, residual = candidate, trial, trial_residual
            damping = max(damping * 0.3, 1e-9)
            if np.max(np.abs(step)) < tolerance:
                break
        else:
            damping *= 10.0
            if damping > 1e3:
                break
    return q


def solve_ik(
    human: HumanModel,
    markers: MarkerData,
    weights: dict[str, float] | None = None,
    regularization: float = 1e-4,
    progress: Callable[[int, int], None] | None = None,
    q_start: NDArray[np.float64] | None = None,
) -> IkResult:
    """Fit every frame of a trial.

    Args:
        human: The model (its marker frames name the markers to fit).
        markers: The trial; markers the model has that the trial lacks are an error, markers
            the trial has that the model lacks are ignored.
        weights: Marker name → weight (1 by default).
        regularization: λ of the pull towards the previous frame.
        progress: Called with (frame, frames) after each frame.
        q_start: Starting guess for the first frame (the neutral pose placed on the markers by
            default).

    Raises:
        ChannelNotFoundError: A marker of the model is not in the trial.
    """
    names = tuple(n for n in human.markers)
    trial = markers.select(names)
    fit = MarkerFit(human, names)
    w = np.array([1.0 if weights is None else weights.get(n, 1.0) for n in names])
    first = trial.positions_m[0]
    seen = ~np.isnan(first).any(axis=1)
    q = (
        q_start.copy()
        if q_start is not None
        else _initial_pelvis(fit, human.neutral(), first, seen)
    )
    if q_start is None:
        # A first solve without the pull settles the starting pose from the neutral one.
        q = solve_frame(fit, first, w, q, regularization=0.0, iterations=200)
    frames = trial.n_frames
    solutions = np.zeros((frames, human.model.nq))
    errors = np.full((frames, len(names)), np.nan)
    for frame in range(frames):
        measured = trial.positions_m[frame]
        q = solve_frame(fit, measured, w, q, regularization)
        solutions[frame] = q
        errors[frame] = np.linalg.norm(fit.positions(q) - measured, axis=1)
        if progress is not None:
            progress(frame + 1, frames)
    with np.errstate(invalid="ignore"):
        frame_rms = np.sqrt(np.nanmean(errors**2, axis=1))
        per_marker = np.sqrt(np.nanmean(errors**2, axis=0))
    return IkResult(
        trial.times_s,
        solutions,
        frame_rms,
        np.nanmax(errors, axis=1),
        {n: float(v) for n, v in zip(names, per_marker, strict=True)},
        names,
    )


def calibrate_marker_placements(
    human: HumanModel, markers: MarkerData, frames: list[int] | None = None, rounds: int = 4
) -> HumanModel:
    """Move the model's markers to where the subject's markers sit on its segments.

    Alternates inverse kinematics on a few frames with placing each marker at the mean of its
    measured positions expressed in its segment's frame (the idea of OpenSim's marker placer,
    applied to several frames). Segment lengths stay as they are.

    Args:
        human: The model with generic placements.
        markers: A trial (a static one is best; a slow part of the motion does).
        frames: The frames to use (10 spread over the trial by default).
        rounds: Alternations.
    """
    names = human.markers
    trial = markers.select(names)
    chosen = frames or list(np.linspace(0, trial.n_frames - 1, 10).round().astype(int))
    placements = {
        n: (
            segment_of(human, n),
            tuple(human.model.frames[human.frame_id(n)].placement.translation),
        )
        for n in names
    }
    current = human
    for _ in range(rounds):
        sub = MarkerData(names, trial.positions_m[chosen], trial.rate_hz)
        result = solve_ik(current, sub, regularization=0.0)
        data = current.model.createData()
        local: dict[str, list[NDArray[np.float64]]] = {n: [] for n in names}
        for row, q in enumerate(result.q):
            pin.forwardKinematics(current.model, data, q)
            for column, n in enumerate(names):
                point = sub.positions_m[row, column]
                if np.isnan(point).any():
                    continue
                joint = current.segments[placements[n][0]]
                local[n].append(data.oMi[joint].actInv(point))
        for n in names:
            if local[n]:
                placements[n] = (placements[n][0], tuple(np.mean(local[n], axis=0)))
        base = current.dimensions
        current = build_human_model(
            base,
            {n: (s, (float(p[0]), float(p[1]), float(p[2]))) for n, (s, p) in placements.items()},
        )
    return current


def segment_of(human: HumanModel, marker: str) -> str:
    """The segment a marker is attached to."""
    joint = human.model.frames[human.frame_id(marker)].parentJoint
    for segment, index in human.segments.items():
        if index == joint:
            return segment
    raise HumanModelError(f"marker {marker!r} is not on a segment")
