"""A URDF's boxes, cylinders and spheres are meshes for the contact point too (Talos has some)."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from exobench.estimation.contact.contact_point import _primitive_mesh


def test_each_primitive_becomes_a_closed_mesh_of_its_size():
    box = _primitive_mesh(coal.Box(0.1, 0.2, 0.3))
    np.testing.assert_allclose(box.bounds, [[-0.05, -0.1, -0.15], [0.05, 0.1, 0.15]])
    assert box.volume == pytest.approx(0.1 * 0.2 * 0.3)
    cylinder = _primitive_mesh(coal.Cylinder(0.05, 0.4))
    np.testing.assert_allclose(cylinder.bounds[:, 2], [-0.2, 0.2])
    assert cylinder.volume == pytest.approx(np.pi * 0.05**2 * 0.4, rel=0.01)
    sphere = _primitive_mesh(coal.Sphere(0.1))
    assert sphere.volume == pytest.approx(4.0 / 3.0 * np.pi * 0.1**3, rel=0.01)
    assert all(m.is_watertight for m in (box, cylinder, sphere))
    assert _primitive_mesh(object()) is None
