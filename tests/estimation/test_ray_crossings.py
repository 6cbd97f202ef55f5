"""The compiled ray–mesh crossings (`mesh_crossings`) against trimesh's Embree query."""

from __future__ import annotations

import numpy as np
import pytest

from exobench.estimation.contact.contact_point import LinkMeshes, MeshTriangles, mesh_crossings


@pytest.fixture(scope="module")
def meshes(jvrc):
    return LinkMeshes(jvrc)


def test_every_link_is_crossed_where_embree_crosses_it(jvrc, meshes):
    rng = np.random.default_rng(11)
    checked = 0
    for joint in range(1, jvrc.pinocchio.njoints):
        mesh = meshes.joint_mesh(joint)
        if mesh is None:
            continue
        triangles = meshes.joint_triangles(joint)
        assert triangles is not None and triangles.vertices.shape == (len(mesh.faces), 3, 3)
        for _ in range(12):
            # Rays from well outside the link towards a random point near its surface.
            target = mesh.vertices[rng.integers(len(mesh.vertices))] + rng.normal(0, 0.005, 3)
            direction = rng.normal(size=3)
            direction /= np.linalg.norm(direction)
            origin = target - 0.5 * direction
            points, faces, normals, along = mesh_crossings(triangles, origin, direction)
            expected, _, _ = mesh.ray.intersects_location(
                origin[None], direction[None], multiple_hits=True
            )
            # Embree works in single precision: crossings agree within 1e-5 m, and a ray
            # grazing an edge may count once or twice; every crossing of one is one of the
            # other's.
            for found, others in ((points, expected), (expected, points)):
                for p in found:
                    assert len(others) and np.min(np.linalg.norm(others - p, axis=1)) < 1e-5
            np.testing.assert_allclose(along, (points - origin) @ direction, atol=1e-12)
            np.testing.assert_array_equal(normals, mesh.face_normals[faces])
            checked += len(points)
    assert checked > 300


def test_a_cube_is_crossed_twice_at_its_faces():
    import trimesh

    cube = MeshTriangles.of(trimesh.creation.box(extents=(2.0, 2.0, 2.0)))
    origin = np.array([-5.0, 0.3, -0.2])
    points, _, normals, along = mesh_crossings(cube, origin, np.array([1.0, 0.0, 0.0]))
    order = np.argsort(along)
    np.testing.assert_allclose(points[order], [[-1.0, 0.3, -0.2], [1.0, 0.3, -0.2]], atol=1e-12)
    np.testing.assert_allclose(normals[order], [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], atol=1e-12)
    np.testing.assert_allclose(along[order], [4.0, 6.0], atol=1e-12)
    # Behind the origin nothing counts; parallel to the faces nothing either.
    assert len(mesh_crossings(cube, np.array([5.0, 0.3, -0.2]), np.array([1.0, 0, 0]))[0]) == 0
    assert len(mesh_crossings(cube, np.array([-5.0, 3.0, 0.0]), np.array([1.0, 0, 0]))[0]) == 0
