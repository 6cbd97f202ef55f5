"""The robot's self-collision model: convex hulls of its collision meshes, the pairs that count.

The URDF's collision meshes are loaded by Pinocchio and replaced by their convex hulls (coal's
GJK on convex shapes is about a hundred times faster than on triangle soups, and a hull is a
safe envelope of its mesh). A pair counts unless its links are neighbours — one joint placement
of nonzero length apart, co-located joints such as a 3-axis hip counted as one — or already
touch in the standing posture (the way an SRDF disables the pairs that always touch).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.robot.geometry import load_geometry
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import solve_standing_posture

FloatArray = NDArray[np.float64]

TOUCHING_AT_REST_M = 0.011
"""Pairs closer than this in the standing posture are taken as touching by design [m].

Above the feasibility barrier's 1 cm (`FeasibilityConfig.self_collision_min_m`): a pair that
rests closer than the barrier keeps (G1's elbow and wrist hulls, 9.5 mm) would make every step's
QP infeasible from the start, and the barrier would yield everywhere."""


@dataclass(frozen=True)
class ClosestPair:
    """The closest pair of links in a configuration.

    Attributes:
        distance_m: Their distance, negative when the hulls overlap [m].
        links: The two collision bodies.
    """

    distance_m: float
    links: tuple[str, str]


def _ancestors(model: pin.Model, joint: int) -> list[int]:
    chain = [joint]
    while joint > 0:
        joint = int(model.parents[joint])
        chain.append(joint)
    return chain


def link_distance(model: pin.Model, a: int, b: int) -> int:
    """Number of joint placements of nonzero length between the links of joints ``a``, ``b``."""
    up_a, up_b = _ancestors(model, a), _ancestors(model, b)
    common = next(j for j in up_a if j in up_b)
    path = up_a[: up_a.index(common)] + up_b[: up_b.index(common)]
    return sum(1 for j in path if np.linalg.norm(model.jointPlacements[j].translation) > 1e-6)


class SelfCollisionModel:
    """The robot's collision hulls and the pairs that are checked.

    Args:
        robot: The robot model.

    Raises:
        RobotModelError: If the URDF has no collision geometry.
    """

    def __init__(self, robot: RobotModel) -> None:
        model = robot.pinocchio
        geometry = load_geometry(robot, pin.GeometryType.COLLISION)
        for item in geometry.geometryObjects:
            shape = item.geometry
            if hasattr(shape, "buildConvexHull"):
                shape.buildConvexHull(True, "Qt")
                item.geometry = shape.convex
        objects = geometry.geometryObjects
        for i in range(geometry.ngeoms):
            for j in range(i + 1, geometry.ngeoms):
                if link_distance(model, objects[i].parentJoint, objects[j].parentJoint) >= 2:
                    geometry.addCollisionPair(pin.CollisionPair(i, j))
        self.model = model
        self.geometry = geometry
        self.data = model.createData()
        # Each hull's bounding sphere (in its own frame): two spheres farther apart than their
        # radii bound the hulls' distance from below, which spares most pairs the GJK query.
        centres, radii = [], []
        for item in objects:
            item.geometry.computeLocalAABB()
            centres.append(np.asarray(item.geometry.aabb_center, dtype=float))
            radii.append(float(item.geometry.aabb_radius))
        self._centres = np.array([[*c, 1.0] for c in centres]).reshape(-1, 4, 1)
        self._radii = np.array(radii)
        self._set_pairs()
        rest = self.distances(solve_standing_posture(robot).q)
        for index in sorted(np.flatnonzero(rest < TOUCHING_AT_REST_M), reverse=True):
            geometry.removeCollisionPair(geometry.collisionPairs[int(index)])
        self._set_pairs()

    def _set_pairs(self) -> None:
        self.geometry_data = self.geometry.createData()
        pairs = self.geometry.collisionPairs
        self._first = np.array([int(p.first) for p in pairs], dtype=int)
        self._second = np.array([int(p.second) for p in pairs], dtype=int)

    @property
    def pair_count(self) -> int:
        """Number of pairs checked."""
        return len(self.geometry.collisionPairs)

    def lower_bounds(self, q: FloatArray) -> FloatArray:
        """A lower bound of every checked pair's distance at ``q``, from bounding spheres [m].

        Also places the hulls at ``q`` for the exact queries that follow.
        """
        pin.updateGeometryPlacements(self.model, self.data, self.geometry, self.geometry_data, q)
        placements = np.array([placement.homogeneous for placement in self.geometry_data.oMg])
        centres = (placements @ self._centres)[:, :3, 0]
        gap = np.linalg.norm(centres[self._first] - centres[self._second], axis=1)
        return np.asarray(gap - self._radii[self._first] - self._radii[self._second])

    def distances(self, q: FloatArray, below_m: float = np.inf) -> FloatArray:
        """Distance of every checked pair at ``q`` [m] (negative: overlapping hulls).

        Args:
            q: The configuration.
            below_m: Pairs whose bounding spheres are farther apart than this get that lower
                bound (more than ``below_m``) instead of their exact distance [m].
        """
        bounds = self.lower_bounds(q)
        for k in np.flatnonzero(bounds < below_m):
            result = pin.computeDistance(self.geometry, self.geometry_data, int(k))
            bounds[k] = result.min_distance
        return bounds

    def closest(self, q: FloatArray) -> ClosestPair:
        """The closest checked pair at ``q``.

        The pairs are queried nearest bound first; once a bound exceeds the closest distance
        found, no pair left can be closer.
        """
        bounds = self.lower_bounds(q)
        best, index = np.inf, 0
        for k in np.argsort(bounds):
            if bounds[k] >= best:
                break
            distance = pin.computeDistance(self.geometry, self.geometry_data, int(k)).min_distance
            if distance < best:
                best, index = distance, int(k)
        pair = self.geometry.collisionPairs[index]
        objects = self.geometry.geometryObjects
        return ClosestPair(float(best), (objects[pair.first].name, objects[pair.second].name))

    def pairs_near(self, configurations: FloatArray, within_m: float) -> pin.GeometryModel:
        """The hulls with only the pairs that come within ``within_m`` along ``configurations``.

        A solver that watches pairs at every step need not watch those that stay far apart
        all along a motion close to ``configurations``; the full model still checks the result.

        Args:
            configurations: (samples x nq) configurations of the motion.
            within_m: How near a pair must come to be kept [m].
        """
        near = np.zeros(self.pair_count, dtype=bool)
        for q in configurations:
            near |= self.distances(q, below_m=within_m) < within_m
        geometry = self.geometry.copy()
        pairs = list(self.geometry.collisionPairs)
        geometry.removeAllCollisionPairs()
        for keep, pair in zip(near, pairs, strict=True):
            if keep:
                geometry.addCollisionPair(pin.CollisionPair(pair.first, pair.second))
        return geometry
