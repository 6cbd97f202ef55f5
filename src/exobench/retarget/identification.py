"""`identify_morphing`: the morphing and the motion, identified together from a marker trajectory.

One objective (Ayusawa & Yoshida 2017): ``Σ_t Σ_j |p_j(q_t; s, o) − m_j(t)|²`` over the motion
``q_t``, the segment scales ``s`` and the marker offsets ``o``, plus weak priors that hold what
the motion does not excite (a constant joint angle traded against the offsets of the markers
beyond it; a segment that never moves relative to its markers): scales at their current values,
offsets at their landmarks stretched with their links, unobserved joints at rest.

It is minimized by Gauss–Newton on all unknowns at once, a step that raises the objective
halved until it lowers it (`MAX_HALVINGS`). The normal matrix is block-arrow shaped
(one ``nv × nv`` block per frame, coupled only through the morphing's few unknowns), so each
step eliminates the frames (Schur complement) and solves for the morphing first, then each
frame: ``O(frames)`` work. A scale never changes a rotation, so for given joint angles a marker
is linear in ``(s, o)`` (`marker_position_terms`), which gives the morphing's Jacobian exactly.
The motion starts from a frame-by-frame marker IK with the landmarks' offsets.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.linalg import solve_triangular

from exobench.errors import RetargetError
from exobench.retarget.landmarks import RobotLandmark
from exobench.retarget.marker_ik import MarkerFit, fit_markers
from exobench.retarget.morphed_model import (
    MarkerPositionTerms,
    MarkerSite,
    MorphedModel,
    Morphing,
    nominal_offsets,
)
from exobench.retarget.segments import MorphSegment

FloatArray = NDArray[np.float64]

MAX_HALVINGS = 4
"""How often a step that raises the objective is halved before the fit counts as converged."""

# Frames whose blocks are formed at once (about 30 MB of arrays for 40 markers).
_FRAMES_PER_CHUNK = 128


@dataclass(frozen=True)
class IdentificationResult:
    """The identified morphing and motion.

    Attributes:
        morphing: Scales and marker offsets.
        fit: The motion on the morphed robot and the marker residuals.
        rms_history_m: Marker RMS before the first step and after each [m].
    """

    morphing: Morphing
    fit: MarkerFit
    rms_history_m: tuple[float, ...]

    @property
    def marker_rms_m(self) -> float:
        """RMS of the final marker residuals [m]."""
        return float(np.sqrt(np.nanmean(self.fit.residuals_m**2)))


@dataclass(frozen=True)
class PriorWeights:
    """Weights of the priors (a marker's squared error over one frame weighs 1 [m²]).

    Attributes:
        scale_m2: Of a scale at 1, per unit scale² [m²].
        offset: Of an offset at its stretched landmark, in frames' worth of that marker [-].
        rest_posture_m2_per_rad2: Of a joint at its rest angle [m²/rad²], tiny: it only holds
            joints that no marker sees.
    """

    scale_m2: float = 1e-3
    offset: float = 0.1
    rest_posture_m2_per_rad2: float = 1e-6


@dataclass(frozen=True)
class _Problem:
    """The identification's data: the model, the markers, the priors."""

    model: pin.Model
    sites: list[MarkerSite]
    segments: tuple[MorphSegment, ...]
    landmarks: dict[str, RobotLandmark]
    markers: FloatArray
    rest: FloatArray
    weights: PriorWeights

    @property
    def n_segments(self) -> int:
        return len(self.segments)

    @cached_property
    def terms(self) -> MarkerPositionTerms:
        """The markers' linear terms (their chains do not change from step to step)."""
        return MarkerPositionTerms(self.model, self.sites, self.segments)

    def unknowns(self, morphing: Morphing) -> FloatArray:
        """Scales, then each marker's offset in its joint's frame."""
        values = [morphing.scales[s.name] for s in self.segments]
        for site in self.sites:
            values.extend(site.offset_in_joint(morphing.offsets_m[site.name]))
        return np.array(values)

    def morphing(self, values: FloatArray) -> Morphing:
        """The morphing of a vector of unknowns."""
        n = self.n_segments
        return Morphing(
            scales={s.name: float(values[k]) for k, s in enumerate(self.segments)},
            offsets_m={
                site.name: site.offset_in_link(values[n + 3 * m : n + 3 * m + 3])
                for m, site in enumerate(self.sites)
            },
        )

    def offset_prior(self, m: int, values: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Marker ``m``'s offset prior: its residual and the residual's Jacobian.

        ``o − (s_link R ô + t)``: the landmark ``ô`` on its link stretched by the link's scale
        (``R``, ``t``: the link in its joint's frame), linear in the unknowns.
        """
        site, n = self.sites[m], self.n_segments
        block = slice(n + 3 * m, n + 3 * m + 3)
        direction = site.link_in_joint.rotation @ np.asarray(self.landmarks[site.name].offset_m)
        jacobian = np.zeros((3, values.size))
        jacobian[:, block] = np.eye(3)
        scale = 1.0
        if site.segment is not None:
            jacobian[:, site.segment] = -direction
            scale = values[site.segment]
        residual = values[block] - (scale * direction + site.link_in_joint.translation)
        return residual, jacobian

    def prior_normal_equations(self, values: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The priors' part of the morphing's normal equations (``H``, ``g`` at ``values``)."""
        n, w_s = self.n_segments, self.weights.scale_m2
        h = np.zeros((values.size, values.size))
        g = np.zeros(values.size)
        h[np.arange(n), np.arange(n)] += w_s
        g[:n] -= w_s * (values[:n] - 1.0)
        w = self.weights.offset * self.markers.shape[0]
        for m in range(len(self.sites)):
            residual, jacobian = self.offset_prior(m, values)
            h += w * jacobian.T @ jacobian
            g -= w * jacobian.T @ residual
        return h, g

    def objective(self, q: FloatArray, values: FloatArray) -> tuple[float, FloatArray]:
        """The objective (markers and priors) and the marker residuals (frames x markers) [m]."""
        morphed = MorphedModel(self.model, self.segments, self.sites, self.morphing(values))
        fitted = np.array([morphed.marker_positions(q_t) for q_t in q])
        residuals = np.linalg.norm(fitted - self.markers, axis=2)
        n = self.n_segments
        cost = float(np.nansum(residuals**2))
        cost += self.weights.scale_m2 * float(np.sum((values[:n] - 1.0) ** 2))
        w = self.weights.offset * self.markers.shape[0]
        for m in range(len(self.sites)):
            cost += w * float(np.sum(self.offset_prior(m, values)[0] ** 2))
        rest_cost = float(np.sum((q[:, 7:] - self.rest) ** 2))
        cost += self.weights.rest_posture_m2_per_rad2 * rest_cost
        return cost, residuals

    def gauss_newton_step(self, q: FloatArray, values: FloatArray) -> tuple[FloatArray, FloatArray]:
        """One full Gauss–Newton step on all frames and the morphing (frames eliminated first)."""
        steps, step_m = self.gauss_newton_direction(q, values)
        return self.moved(q, values, steps, step_m, 1.0)

    def moved(
        self,
        q: FloatArray,
        values: FloatArray,
        steps: FloatArray,
        step_m: FloatArray,
        fraction: float,
    ) -> tuple[FloatArray, FloatArray]:
        """The motion and the unknowns moved by ``fraction`` of a step, joints kept in limits."""
        model = self.model
        new_q = np.array(
            [pin.integrate(model, q_t, fraction * step) for q_t, step in zip(q, steps, strict=True)]
        )
        lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
        new_q[:, 7:] = np.clip(new_q[:, 7:], lower, upper)
        return new_q, values + fraction * step_m

    def gauss_newton_direction(
        self, q: FloatArray, values: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The Gauss–Newton step: each frame's (frames x nv) and the morphing's.

        The frames' blocks are formed, factored and eliminated as stacked arrays, a chunk of
        frames at a time (a Python loop per frame over a dozen small products was most of the
        identification's time); only the kinematics is evaluated frame by frame.
        """
        model, markers = self.model, self.markers
        morphed = MorphedModel(model, self.segments, self.sites, self.morphing(values))
        n_m, nv = values.size, model.nv
        h_mm, g_m = self.prior_normal_equations(values)
        rest_weight = np.zeros(nv)
        rest_weight[6:] = self.weights.rest_posture_m2_per_rad2
        regularizer = np.diag(rest_weight) + 1e-9 * np.eye(nv)
        lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
        chunks = []
        for first in range(0, q.shape[0], _FRAMES_PER_CHUNK):
            frames = slice(first, min(first + _FRAMES_PER_CHUNK, q.shape[0]))
            chunk = self._frame_blocks(morphed, q[frames], markers[frames], regularizer)
            h_tt, g_t, h_tm, h_mm_part, g_m_part = chunk
            g_t[:, 6:] += rest_weight[6:] * (self.rest - q[frames, 7:])
            # A joint at its limit and pushed outwards holds still in that frame (an active
            # set, as in `fit_frame`): a step through the limit would be clipped after the fact,
            # and the morphing solved with it, a person's straight knee on a robot whose knee
            # stops at 0, would not lower the objective.
            joints = q[frames, 7:]
            held_t, held_j = np.nonzero(
                ((joints <= lower + 1e-9) & (g_t[:, 6:] < 0.0))
                | ((joints >= upper - 1e-9) & (g_t[:, 6:] > 0.0))
            )
            if held_t.size:
                dof = 6 + held_j
                h_tt[held_t, dof, :] = 0.0
                h_tt[held_t, :, dof] = 0.0
                h_tt[held_t, dof, dof] = 1.0
                g_t[held_t, dof] = 0.0
                h_tm[held_t, dof, :] = 0.0
            h_mm += h_mm_part
            g_m += g_m_part
            # Eliminate the frames: H_mm −= Σ H_tmᵀ H_tt⁻¹ H_tm (and g_m alike), with
            # H_tt = L Lᵀ: H_tmᵀ H_tt⁻¹ H_tm = (L⁻¹ H_tm)ᵀ (L⁻¹ H_tm).
            factor = np.linalg.cholesky(h_tt)
            reduced = solve_triangular(
                factor,
                np.concatenate([h_tm, g_t[:, :, None]], axis=2),
                lower=True,
                check_finite=False,
            )
            flat = reduced.reshape(-1, n_m + 1)
            h_mm -= flat[:, :n_m].T @ flat[:, :n_m]
            g_m -= flat[:, :n_m].T @ flat[:, n_m]
            chunks.append((factor, reduced))
        step_m: FloatArray = np.asarray(np.linalg.solve(h_mm, g_m), dtype=float)
        # Each frame's step: H_tt⁻¹ (g_t − H_tm Δm) = L⁻ᵀ (L⁻¹ g_t − L⁻¹ H_tm Δm).
        steps: FloatArray = np.concatenate(
            [
                solve_triangular(
                    factor,
                    reduced[:, :, n_m:] - reduced[:, :, :n_m] @ step_m[:, None],
                    lower=True,
                    trans="T",
                    check_finite=False,
                )[:, :, 0]
                for factor, reduced in chunks
            ]
        )
        return steps, step_m

    def _frame_blocks(
        self,
        morphed: MorphedModel,
        q: FloatArray,
        markers: FloatArray,
        regularizer: FloatArray,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """The normal equations' blocks of a chunk of frames.

        Returns:
            ``H_tt`` (frames x nv x nv), ``g_t`` (frames x nv, without the rest prior),
            ``H_tm`` (frames x nv x unknowns), and the frames' sums into ``H_mm`` and ``g_m``.
        """
        n_frames, n_markers = markers.shape[:2]
        nv, n_seg = self.model.nv, self.n_segments
        n_m = n_seg + 3 * n_markers
        positions = np.empty((n_frames, n_markers, 3))
        jacobians = np.empty((n_frames, n_markers, 3, nv))
        placements = np.empty((n_frames, self.model.njoints, 4, 4))
        for t in range(n_frames):
            positions[t], jacobians[t], placements[t] = morphed.marker_jacobians_and_placements(
                q[t]
            )
        _, stretch, rotation = self.terms.from_placements(placements)
        # A missing marker drops out: its residual and its rows are zero in that frame.
        seen = np.all(np.isfinite(markers), axis=2)
        mask = seen[:, :, None, None]
        error = np.where(seen[:, :, None], markers - positions, 0.0)
        j_q = np.where(mask, jacobians, 0.0).reshape(n_frames, 3 * n_markers, nv)
        j_s = np.where(mask, stretch, 0.0)  # (frames x markers x 3 x segments)
        r_o = np.where(mask, rotation, 0.0)  # a marker moves with its offset as R o
        e = error.reshape(n_frames, 3 * n_markers)
        j_s_flat = j_s.reshape(n_frames, 3 * n_markers, n_seg)
        j_q_t = np.transpose(j_q, (0, 2, 1))
        h_tt = j_q_t @ j_q + regularizer
        g_t = (j_q_t @ e[:, :, None])[:, :, 0]
        # The morphing's Jacobian is [S | blockdiag(R)]: its products are written per block
        # (Rᵀ R = I), not formed as a dense (3·markers x unknowns) matrix.
        h_tm = np.empty((n_frames, nv, n_m))
        h_tm[:, :, :n_seg] = j_q_t @ j_s_flat
        per_marker = np.transpose(j_q.reshape(n_frames, n_markers, 3, nv), (0, 1, 3, 2)) @ r_o
        h_tm[:, :, n_seg:] = np.transpose(per_marker, (0, 2, 1, 3)).reshape(n_frames, nv, -1)
        h_mm = np.zeros((n_m, n_m))
        g_m = np.zeros(n_m)
        all_s = j_s_flat.reshape(-1, n_seg)
        h_mm[:n_seg, :n_seg] = all_s.T @ all_s
        # Σ over frames and axes of Sᵀ R, marker by marker: (markers x segments x 3).
        by_marker_s = np.transpose(j_s, (1, 3, 0, 2)).reshape(n_markers, n_seg, -1)
        by_marker_r = np.transpose(r_o, (1, 0, 2, 3)).reshape(n_markers, -1, 3)
        cross = np.transpose(by_marker_s @ by_marker_r, (1, 0, 2)).reshape(n_seg, -1)
        h_mm[:n_seg, n_seg:] = cross
        h_mm[n_seg:, :n_seg] = cross.T
        diagonal = np.arange(n_seg, n_m)
        h_mm[diagonal, diagonal] = np.repeat(seen.sum(axis=0), 3).astype(float)
        g_m[:n_seg] = all_s.T @ e.reshape(-1)
        g_m[n_seg:] = (r_o * error[:, :, :, None]).sum(axis=(0, 2)).reshape(-1)
        return h_tt, g_t, h_tm, h_mm, g_m


def identify_morphing(
    model: pin.Model,
    sites: list[MarkerSite],
    segments: tuple[MorphSegment, ...],
    markers: FloatArray,
    q0: FloatArray,
    landmarks: dict[str, RobotLandmark],
    *,
    weights: PriorWeights | None = None,
    steps: int = 12,
    tolerance_m: float = 1e-7,
    progress: Callable[[str], None] | None = None,
) -> IdentificationResult:
    """Identify the morphing and the motion from a marker trajectory.

    Args:
        model: The unstretched robot model (free-flyer base).
        sites: The markers' sites.
        segments: The morphing's segments.
        markers: (frames x markers x 3) measured positions [m] (NaN: missing).
        q0: Configuration to start the first frame's IK from (its joints are also the rest
            posture of the prior).
        landmarks: The markers' landmarks (the starting offsets).
        weights: The priors' weights.
        steps: Gauss–Newton steps at most.
        tolerance_m: Stop when a step lowers the objective by less than this squared per frame
            [m].
        progress: Called with a line of text after each step.

    Returns:
        The morphing, the motion and the residuals.

    Raises:
        RetargetError: If the markers are not frames x markers x 3 or hold no position.
    """
    if markers.ndim != 3 or markers.shape[1] != len(sites) or markers.shape[2] != 3:
        raise RetargetError(f"markers must be frames x {len(sites)} x 3, got {markers.shape}")
    if not np.isfinite(markers).any():
        raise RetargetError("the recording has no marker position in any frame")
    problem = _Problem(
        model, sites, segments, landmarks, markers, q0[7:], weights or PriorWeights()
    )
    scales = {segment.name: 1.0 for segment in segments}
    start = Morphing(scales, nominal_offsets(sites, landmarks, segments, scales))
    fit = fit_markers(MorphedModel(model, segments, sites, start), markers, q0)
    values, q, residuals = problem.unknowns(start), fit.q, fit.residuals_m
    history = [float(np.sqrt(np.nanmean(residuals**2)))]
    cost = problem.objective(q, values)[0]
    for index in range(steps):
        frame_steps, step_m = problem.gauss_newton_direction(q, values)
        # A step that does not lower the objective (it left the region where the
        # linearization holds, or the limits cut it) is halved until it does: a robot far from
        # the person's proportions (Talos's shoulders) overshoots with its first full steps,
        # and stopping there left its fit at 2.3 cm where it converges to 1.1 cm. After
        # `MAX_HALVINGS` halvings the fit has converged.
        for halving in range(MAX_HALVINGS + 1):
            trial_q, trial_values = problem.moved(q, values, frame_steps, step_m, 0.5**halving)
            trial_cost, trial_residuals = problem.objective(trial_q, trial_values)
            if trial_cost < cost:
                break
        else:
            break
        improvement = cost - trial_cost
        q, values, cost, residuals = trial_q, trial_values, trial_cost, trial_residuals
        history.append(float(np.sqrt(np.nanmean(residuals**2))))
        if progress is not None:
            progress(f"identification step {index + 1}: marker RMS {1000 * history[-1]:.3f} mm")
        if improvement < tolerance_m**2 * markers.shape[0]:
            break
    return IdentificationResult(problem.morphing(values), MarkerFit(q, residuals), tuple(history))
