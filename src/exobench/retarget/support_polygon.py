"""The support polygon of the planted soles: margins of a point, and its projection inside."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

FloatArray = NDArray[np.float64]


class SupportPolygon:
    """The convex hull of the sole corners on the floor.

    Args:
        corners_m: (n x 2) corner points of the planted soles on the floor [m].
    """

    def __init__(self, corners_m: FloatArray) -> None:
        points = np.asarray(corners_m, dtype=float)
        hull = ConvexHull(points)
        self.vertices = points[hull.vertices]  # counter-clockwise
        # Each edge as n·p ≤ c with n the outward unit normal.
        nxt = np.roll(self.vertices, -1, axis=0)
        edge = nxt - self.vertices
        self.normals = np.column_stack([edge[:, 1], -edge[:, 0]])
        self.normals /= np.linalg.norm(self.normals, axis=1, keepdims=True)
        self.offsets = np.einsum("ij,ij->i", self.normals, self.vertices)

    def margin(self, point_m: FloatArray) -> float:
        """Distance from ``point_m`` (x, y) to the nearest edge, negative outside [m]."""
        p = np.asarray(point_m, dtype=float)[:2]
        return float(np.min(self.offsets - self.normals @ p))

    def shrunk(self, margin_m: float) -> SupportPolygon:
        """The polygon with every edge moved inwards by ``margin_m`` (corners recomputed)."""
        offsets = self.offsets - margin_m
        n = len(offsets)
        corners = []
        for i in range(n):
            a = np.vstack([self.normals[i - 1], self.normals[i]])
            b = np.array([offsets[i - 1], offsets[i]])
            corners.append(np.linalg.solve(a, b))
        return SupportPolygon(np.array(corners))

    def clamp(self, point_m: FloatArray, margin_m: float) -> FloatArray:
        """The point of the polygon shrunk by ``margin_m`` nearest to ``point_m`` (x, y) [m]."""
        p = np.asarray(point_m, dtype=float)[:2]
        inner = self.shrunk(margin_m)
        if inner.margin(p) >= 0.0:
            return p.copy()
        best, best_distance = p, np.inf
        for a, b in zip(inner.vertices, np.roll(inner.vertices, -1, axis=0), strict=True):
            t = float(np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0))
            candidate = a + t * (b - a)
            distance = float(np.linalg.norm(candidate - p))
            if distance < best_distance:
                best, best_distance = candidate, distance
        return np.asarray(best)
