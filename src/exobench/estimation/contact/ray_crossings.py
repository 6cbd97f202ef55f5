"""`ray_triangle_crossings`: every crossing of a ray with a triangle mesh, in machine code.

The contact point is where the line of action crosses the link's surface (METHOD.md 3.4),
queried every control step. trimesh's Embree query finds the same crossings, but its Python
wrapper costs about 0.7 ms per ray (a multiple-hit query casts again from each hit), more than
the whole rest of the estimator's step; the links' meshes are small (JVRC-1's largest has
1341 triangles), so one compiled pass of the Möller–Trumbore test over the link's triangles
finds every crossing in a few microseconds, in double precision (Embree's are single). The
tests check it against trimesh's Embree query on random rays through every link.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

PARALLEL_TOLERANCE = 1e-15
"""``|det|`` below which the ray is taken as parallel to a triangle's plane [m²]."""


@njit(cache=True)
def ray_triangle_crossings(
    triangles: FloatArray,
    origin: FloatArray,
    direction: FloatArray,
    distances: FloatArray,
    indices: IntArray,
) -> int:  # pragma: no cover - compiled; covered through mesh_crossings
    """Where the ray ``origin + t·direction``, ``t > 0``, crosses each triangle it hits.

    The Möller–Trumbore test: with ``e₁ = v₁ − v₀``, ``e₂ = v₂ − v₀``, ``p = d × e₂``,
    ``det = e₁·p``, the barycentric ``u = (o − v₀)·p / det``, ``v = d·((o − v₀) × e₁) / det``
    and ``t = e₂·((o − v₀) × e₁) / det``; a hit has ``u, v ≥ 0``, ``u + v ≤ 1``, ``t > 0``.

    Args:
        triangles: ``(T, 3, 3)`` vertices of each triangle [m].
        origin: The ray's origin [m].
        direction: Its unit direction [-].
        distances: Out: ``t`` of each crossing, ``T`` long at least [m].
        indices: Out: the triangle of each crossing.

    Returns:
        The number of crossings written.
    """
    d0, d1, d2 = direction[0], direction[1], direction[2]
    found = 0
    for k in range(triangles.shape[0]):
        a0, a1, a2 = triangles[k, 0, 0], triangles[k, 0, 1], triangles[k, 0, 2]
        e10 = triangles[k, 1, 0] - a0
        e11 = triangles[k, 1, 1] - a1
        e12 = triangles[k, 1, 2] - a2
        e20 = triangles[k, 2, 0] - a0
        e21 = triangles[k, 2, 1] - a1
        e22 = triangles[k, 2, 2] - a2
        p0 = d1 * e22 - d2 * e21
        p1 = d2 * e20 - d0 * e22
        p2 = d0 * e21 - d1 * e20
        det = e10 * p0 + e11 * p1 + e12 * p2
        if abs(det) < PARALLEL_TOLERANCE:
            continue
        inverse = 1.0 / det
        s0, s1, s2 = origin[0] - a0, origin[1] - a1, origin[2] - a2
        u = (s0 * p0 + s1 * p1 + s2 * p2) * inverse
        if u < 0.0 or u > 1.0:
            continue
        q0 = s1 * e12 - s2 * e11
        q1 = s2 * e10 - s0 * e12
        q2 = s0 * e11 - s1 * e10
        v = (d0 * q0 + d1 * q1 + d2 * q2) * inverse
        if v < 0.0 or u + v > 1.0:
            continue
        t = (e20 * q0 + e21 * q1 + e22 * q2) * inverse
        if t <= 0.0:
            continue
        distances[found] = t
        indices[found] = k
        found += 1
    return found
