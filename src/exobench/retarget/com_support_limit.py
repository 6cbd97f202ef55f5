"""`CenterOfMassSupportLimit`: a Pink limit that keeps the CoM inside the shrunk support polygon.

With the polygon's edges as ``A p ≤ b`` and the CoM's horizontal Jacobian ``J``, a displacement
``Δq`` keeps the CoM inside the polygon shrunk by ``m`` when

    A J Δq ≤ g (b − m − A c),

``c`` the CoM now and ``g ∈ (0, 1]`` the share of the remaining room one step may take (as in
Pink's configuration limit). An inequality, unlike a task: it does nothing while the CoM is well
inside, and it holds exactly at the margin.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pink.configuration import Configuration
from pink.limits import Limit

from exobench.retarget.support_polygon import SupportPolygon

FloatArray = NDArray[np.float64]


class CenterOfMassSupportLimit(Limit):  # type: ignore[misc]  # pink is untyped here
    """The CoM kept at least ``margin_m`` inside a support polygon.

    Args:
        polygon: The support polygon.
        margin_m: Least distance from its edges [m].
        gain: Share of the remaining room one step may use [-].
    """

    def __init__(self, polygon: SupportPolygon, margin_m: float, gain: float = 0.5) -> None:
        self.polygon = polygon
        self.margin_m = margin_m
        self.gain = gain

    def compute_qp_inequalities(
        self, configuration: Configuration, dt: float
    ) -> tuple[FloatArray, FloatArray]:
        """``(G, h)`` of ``G Δq ≤ h`` (the displacement ``Δq`` in the tangent space)."""
        model, data = configuration.model, configuration.data
        com = pin.centerOfMass(model, data, configuration.q)
        jacobian = pin.jacobianCenterOfMass(model, data, configuration.q)[:2]
        a, b = self.polygon.normals, self.polygon.offsets
        g = a @ jacobian
        h = self.gain * (b - self.margin_m - a @ com[:2])
        return g, h
