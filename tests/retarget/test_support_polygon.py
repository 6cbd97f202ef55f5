"""The support polygon and the CoM inequality, against known answers and finite differences."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.retarget.com_support_limit import CenterOfMassSupportLimit
from exobench.retarget.support_polygon import SupportPolygon

SQUARE = np.array([[0.0, 0.0], [0.2, 0.0], [0.2, 0.1], [0.0, 0.1], [0.1, 0.05]])


def test_margins_shrinking_and_clamping_of_a_rectangle():
    polygon = SupportPolygon(SQUARE)
    assert len(polygon.vertices) == 4  # the inner point is not a corner
    assert polygon.margin([0.1, 0.05]) == pytest.approx(0.05)
    assert polygon.margin([0.19, 0.05]) == pytest.approx(0.01)
    assert polygon.margin([0.25, 0.05]) == pytest.approx(-0.05)
    inner = polygon.shrunk(0.02)
    np.testing.assert_allclose(
        sorted(map(tuple, inner.vertices.round(12))),
        [(0.02, 0.02), (0.02, 0.08), (0.18, 0.02), (0.18, 0.08)],
    )
    np.testing.assert_allclose(polygon.clamp([0.3, 0.05], 0.02), [0.18, 0.05])
    np.testing.assert_allclose(polygon.clamp([0.3, 0.3], 0.02), [0.18, 0.08])
    np.testing.assert_allclose(polygon.clamp([0.1, 0.05], 0.02), [0.1, 0.05])


def test_com_limit_is_the_linearized_margin(jvrc):
    import pink

    model = jvrc.pinocchio
    q = pin.neutral(model)
    q[2] = 0.8
    configuration = pink.Configuration(model, model.createData(), q)
    com = pin.centerOfMass(model, model.createData(), q)[:2]
    polygon = SupportPolygon(com + np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]))
    limit = CenterOfMassSupportLimit(polygon, margin_m=0.02, gain=1.0)
    g, h = limit.compute_qp_inequalities(configuration, 0.01)
    np.testing.assert_allclose(h, 0.08)  # 10 cm to each edge, less the 2 cm margin
    rng = np.random.default_rng(0)
    for _ in range(5):
        dq = 1e-6 * rng.normal(size=model.nv)
        moved = pin.centerOfMass(model, model.createData(), pin.integrate(model, q, dq))[:2]
        exact = polygon.normals @ (moved - com)
        np.testing.assert_allclose(g @ dq, exact, atol=1e-11)
