"""`support_mask`: the velocity columns that move a joint's body (the joints that carry it)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def support_mask(model: pin.Model, joint: int) -> FloatArray:
    """1 on the velocity columns of the joints from the root to ``joint``, 0 elsewhere.

    A point on ``joint``'s body moves only with those joints: masking Pinocchio's world-frame
    ``data.J`` (every joint's motion subspace) with it gives the body's Jacobian.
    """
    mask = np.zeros(model.nv)
    for carrier in model.supports[joint]:
        start = model.idx_vs[carrier]
        mask[start : start + model.nvs[carrier]] = 1.0
    return mask
