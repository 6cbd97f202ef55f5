"""`JointPostureTask`: Pink's posture task with its QP objective written out.

Pink's `PostureTask` forms its objective as every task does, through a diagonal weight matrix
and the Jacobian ``[0 | I]`` multiplied out (two 44 x 44 by 44 x 50 products per QP for JVRC-1).
For a scalar cost ``w``, gain ``α`` and error ``e = q* ⊖ q`` (joints only) the same objective
is, with ``ε = −w α e``,

    H = w² diag(0₆, I) + μ I,   c = (0₆, −w ε),   μ = λ εᵀε,

``λ`` the Levenberg–Marquardt damping: Pink's ``(H, c)`` to round-off.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pink.configuration import Configuration
from pink.tasks import PostureTask
from pink.utils import get_root_joint_dim

FloatArray = NDArray[np.float64]


class JointPostureTask(PostureTask):  # type: ignore[misc]  # pink is untyped here
    """Pink's posture task (a scalar cost), its objective without the weight matrices.

    Args:
        cost: Cost of the joints' error [cost/rad].
        lm_damping: Levenberg–Marquardt damping [-].
        gain: Task gain [-].
    """

    def __init__(self, cost: float, lm_damping: float = 0.0, gain: float = 1.0) -> None:
        super().__init__(cost=float(cost), lm_damping=lm_damping, gain=gain)

    def compute_qp_objective(self, configuration: Configuration) -> tuple[FloatArray, FloatArray]:
        """Pink's ``(H, c)`` of the posture task (see the module)."""
        _, root_nv = get_root_joint_dim(configuration.model)
        nv = configuration.model.nv
        weighted_error = -self.gain * self.compute_error(configuration) * self.cost
        mu = self.lm_damping * float(weighted_error @ weighted_error)
        h = mu * np.eye(nv)
        joints = np.arange(root_nv, nv)
        h[joints, joints] += self.cost * self.cost
        c = np.zeros(nv)
        c[root_nv:] = -weighted_error * self.cost
        return h, c
