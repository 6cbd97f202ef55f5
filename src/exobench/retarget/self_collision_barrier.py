"""`WholeArraySelfCollisionBarrier`: Pink's self-collision barrier with its Jacobian in array form.

Pink's `SelfCollisionBarrier` builds each row of its Jacobian in a Python loop (two joint
Jacobians, two cross products and an `allclose` per pair, at every QP): most of the
feasibility stage's time. The rows are the same written over all pairs at once: for a pair with
nearest points ``w₁``, ``w₂`` and ``n = (w₁ − w₂)/|w₁ − w₂|``,

    J = nᵀ v(w₁) − nᵀ v(w₂),    nᵀ v(w) = [n; w × n]ᵀ (v₀, ω),

``(v₀, ω)`` a joint's spatial velocity at the world origin (the columns of Pinocchio's
``data.J``), masked to the joints that carry the hull; a pair whose nearest points coincide
gets a zero row, as in Pink. The barrier's value, objective and inequalities are Pink's, with
the pairs' distances read once per configuration.

`DistanceConfiguration` is Pink's configuration that computes the collision pairs' distances
on each update and not also their collisions, which the barrier never reads.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pink.barriers import SelfCollisionBarrier
from pink.configuration import Configuration
from pink.utils import get_root_joint_dim

from exobench.retarget.support_mask import support_mask

FloatArray = NDArray[np.float64]


class DistanceConfiguration(Configuration):  # type: ignore[misc]  # pink is untyped here
    """A Pink configuration whose update computes the pairs' distances (not their collisions).

    Attributes:
        pair_distances: The collision pairs' distances at ``q``, as an array [m].
    """

    pair_distances: FloatArray

    def update(self, q: FloatArray | None = None) -> None:
        """Forward kinematics, joint Jacobians and the collision pairs' distances at ``q``."""
        if q is not None:
            q_readonly = q.copy()
            q_readonly.setflags(write=False)
            self.q = q_readonly
        self.pair_distances = np.zeros(0)
        if self.collision_model is not None:
            pin.computeDistances(
                self.model, self.data, self.collision_model, self.collision_data, self.q
            )
            self.pair_distances = np.array(
                [result.min_distance for result in self.collision_data.distanceResults]
            )
        pin.computeJointJacobians(self.model, self.data, self.q)
        pin.updateFramePlacements(self.model, self.data)

    def check_limits(self, tol: float = 1e-6, safety_break: bool = True) -> None:
        """Pink's check that the joints are within their limits, over all joints at once.

        Raises:
            NotWithinConfigurationLimits: For the first joint outside its limits, as Pink does.
        """
        upper, lower = self.model.upperPositionLimit, self.model.lowerPositionLimit
        root_nq, _ = get_root_joint_dim(self.model)
        q = self.q[root_nq:]
        limited = upper[root_nq:] > lower[root_nq:] + tol
        outside = limited & ((q < lower[root_nq:] - tol) | (q > upper[root_nq:] + tol))
        if outside.any():
            # Pink's own loop raises (or warns) for the first joint outside its limits.
            super().check_limits(tol, safety_break)


def pair_distances(configuration: Configuration) -> FloatArray:
    """The collision pairs' distances of a configuration (cached by `DistanceConfiguration`)."""
    if isinstance(configuration, DistanceConfiguration):
        return configuration.pair_distances
    results = configuration.collision_data.distanceResults
    return np.array([result.min_distance for result in results])


def _allclose(a: FloatArray, b: FloatArray) -> bool:
    """`numpy.allclose` with its default tolerances, for finite arrays, without its overhead."""
    return bool(np.all(np.abs(a - b) <= 1e-8 + 1e-5 * np.abs(b)))


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise ``a × b`` of (n x 3) arrays (`numpy.cross` costs tens of µs on small arrays)."""
    return np.column_stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ]
    )


class WholeArraySelfCollisionBarrier(SelfCollisionBarrier):  # type: ignore[misc]
    """Pink's self-collision barrier, its Jacobian computed over all watched pairs at once.

    Args:
        n_collision_pairs: How many of the closest pairs the barrier watches.
        gain: Barrier gain [1/s].
        safe_displacement_gain: Gain of Pink's safe-displacement term.
        d_min: Least distance kept between the hulls of a pair [m].
    """

    def __init__(
        self,
        n_collision_pairs: int,
        gain: float = 1.0,
        safe_displacement_gain: float = 1.0,
        d_min: float = 0.02,
    ) -> None:
        super().__init__(n_collision_pairs, gain, safe_displacement_gain, d_min)
        # Per collision model (by id, the model kept alive with its masks).
        self._masks: dict[int, tuple[pin.GeometryModel, FloatArray, FloatArray]] = {}
        self._q: FloatArray | None = None
        self._jacobian = np.zeros((0, 0))
        self._barrier = np.zeros(0)

    def _refresh(self, configuration: Configuration) -> None:
        # Pink's cache, kept as it is: a configuration within allclose of the last one reuses
        # its Jacobian and barrier values.
        if self._q is None or not _allclose(self._q, configuration.q):
            self._q = configuration.q
            self._jacobian = self.compute_jacobian(configuration)
            self._barrier = self.compute_barrier(configuration)

    def compute_barrier(self, configuration: Configuration) -> FloatArray:
        """The ``dim`` smallest pair distances less ``d_min`` (Pink's barrier value) [m]."""
        distances = pair_distances(configuration) - self.d_min
        return np.asarray(distances[np.argpartition(-distances, -self.dim)[-self.dim :]])

    def compute_qp_objective(self, configuration: Configuration) -> tuple[FloatArray, FloatArray]:
        """Pink's safe-displacement term ``(H, c)`` (its cache as Pink keeps it)."""
        self._refresh(configuration)
        nv = configuration.model.nv
        h, c = np.zeros((nv, nv)), np.zeros(nv)
        if self.safe_displacement_gain > 1e-6:
            self.safe_displacement = self.compute_safe_displacement(configuration)
            weight = self.safe_displacement_gain / np.linalg.norm(self._jacobian) ** 2
            h += weight * np.eye(nv)
            c += -weight * self.safe_displacement
        return h, c

    def compute_qp_inequalities(
        self, configuration: Configuration, dt: float = 1e-3
    ) -> tuple[FloatArray, FloatArray]:
        """Pink's barrier inequalities ``(G, h)`` of ``G Δq ≤ h``, a pair inside ``d_min`` held."""
        self._refresh(configuration)
        bound = np.array(
            [self.gain[i] * self.gain_function(self._barrier[i]) for i in range(self.dim)]
        )
        # A pair already closer than d_min is held there, not asked to part at gain times its
        # shortfall: from inside (4 cm at 50 /s: 2 m/s) no step could, and the QP, left without
        # a solution, dropped the barrier altogether. Held, ``q̇ = 0`` always satisfies it.
        return -self._jacobian / dt, np.maximum(bound, 0.0)

    def _pair_masks(self, configuration: Configuration) -> tuple[FloatArray, FloatArray]:
        """Per pair, the velocity columns that move its first and its second hull (pairs x nv).

        Worked out once per collision model: a pair's hulls never change their joints.
        """
        collision_model = configuration.collision_model
        key = id(collision_model)
        if key not in self._masks:
            model = configuration.model
            objects = collision_model.geometryObjects
            masks = {}
            for pair in collision_model.collisionPairs:
                for index in (int(pair.first), int(pair.second)):
                    if index not in masks:
                        masks[index] = support_mask(model, int(objects[index].parentJoint))
            pairs = collision_model.collisionPairs
            first = np.array([masks[int(p.first)] for p in pairs]).reshape(len(pairs), -1)
            second = np.array([masks[int(p.second)] for p in pairs]).reshape(len(pairs), -1)
            self._masks[key] = (collision_model, first, second)
        return self._masks[key][1], self._masks[key][2]

    def compute_jacobian(self, configuration: Configuration) -> FloatArray:
        """The barrier's Jacobian: one row per watched pair, Pink's rows (see the module)."""
        data = configuration.data
        results = configuration.collision_data.distanceResults
        distances = pair_distances(configuration)
        closest = np.argpartition(-distances, -self.dim)[-self.dim :]
        first_masks, second_masks = self._pair_masks(configuration)
        nearest = np.array(
            [
                (results[k].getNearestPoint1(), results[k].getNearestPoint2())
                for k in closest.tolist()
            ]
        ).reshape(-1, 2, 3)
        first, second = nearest[:, 0], nearest[:, 1]
        gap = first - second
        length = np.sqrt(np.einsum("ij,ij->i", gap, gap))
        # Pink leaves the row of a pair whose nearest points coincide at zero (np.allclose).
        touching = np.all(np.abs(gap) <= 1e-8 + 1e-5 * np.abs(second), axis=1)
        # The distance is |p₁ − p₂| apart and −|p₁ − p₂| overlapping (each nearest point then
        # lies inside the other hull): its rate is ±n·(ṗ₁ − ṗ₂), the sign the distance's. Without
        # it a pair that overlapped was driven deeper, 4-12 cm into a Talos shin.
        sign = np.where(distances[closest] < 0.0, -1.0, 1.0)
        normal = sign[:, None] * gap / np.where(touching, 1.0, length)[:, None]
        # Both hulls' points at once: [n; w × n]ᵀ (v₀, ω) for w = w₁, then w = w₂.
        points = np.vstack([first, second])
        normals = np.vstack([normal, normal])
        directions = np.hstack([normals, _cross(points, normals)]) @ data.J
        count = closest.size
        rows = (
            directions[:count] * first_masks[closest] - directions[count:] * second_masks[closest]
        )
        rows[touching] = 0.0
        return np.asarray(rows)
