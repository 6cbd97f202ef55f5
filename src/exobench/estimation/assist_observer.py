"""`AssistTorqueObserver`: the momentum-based observer of the assist torque at one joint.

Derivation (METHOD.md Chapter 5.1; the thesis's Eq. 5.5 has sign and Δt slips). The assisted
joint's row of the dynamics carries no contact force (true of the waist):
``M_j(q) v̇ + h_j(q, v) = τ_j + τ_ast``. Along the path, quasi-statically, ``h_j ≈ f(x)`` (the
torque the joint needs without the device) and the joint's momentum is ``p = m(x) θ̇_j`` with
``m(x) = M_jj(q(x))`` (couplings to the other joints neglected), so ``ṗ ≈ τ_j + τ_ast − f(x)``.
The residual

    r(t) = K [ p(t) − p(0) − ∫₀ᵗ (τ_j − f(x) + r) ds ]

obeys ``ṙ = K (τ_ast − r)``: ``r`` is ``τ_ast`` low-passed at ``K`` [1/s], with no joint
acceleration needed. The torque sensor read at ``t[k+1]`` reports the torque applied over
the period that ends there, so for inputs held over a control period ``Δt`` the exact discrete
form is

    r[k+1] = e^{−KΔt} r[k] + (1 − e^{−KΔt}) ( (p[k+1] − p[k]) / Δt − τ_j[k+1] + f̄ ),

with ``f̄`` the mean of ``f`` over the period. At rest it is the low-passed ``f(x) − τ_j``.
Initialization: ``zero`` (``r = 0``) or the thesis's ``offset`` (``r = f(x(0))``: the device is
taken to carry the load already). Sign: METHOD.md's (a device that lifts the trunk gives a
negative assist on JVRC-1's ``WAIST_P``).
"""

from __future__ import annotations

import math
from typing import Literal

from exobench.errors import InvalidParameterError
from exobench.motion.path_table import PathTable

Initialization = Literal["zero", "offset"]


class AssistTorqueObserver:
    """Estimates ``τ_ast`` at one joint from its torque sensor, its velocity and ``f(x)``.

    Args:
        reference: ``f(x)`` of the joint [N·m].
        inertia: ``m(x) = M_jj(q(x))`` [kg·m²]; None for the quasi-static observer (``p = 0``).
        gain_per_s: Observer gain ``K`` [1/s].
        period_s: Control period ``Δt`` [s].
        initialization: ``zero`` or ``offset``.
    """

    def __init__(
        self,
        reference: PathTable,
        inertia: PathTable | None,
        gain_per_s: float,
        period_s: float,
        initialization: Initialization = "zero",
    ) -> None:
        if gain_per_s <= 0 or period_s <= 0:
            raise InvalidParameterError("observer gain [1/s] and period [s] must be positive")
        self.reference = reference
        self.inertia = inertia
        self.gain_per_s = gain_per_s
        self.period_s = period_s
        self.initialization = initialization
        self._decay = math.exp(-gain_per_s * period_s)
        self.estimate_Nm = 0.0
        self._momentum = 0.0
        self._need = 0.0

    def _momentum_at(self, x: float, joint_velocity: float) -> float:
        if self.inertia is None:
            return 0.0
        return self.inertia.scalar(x)[0] * joint_velocity

    def reset(self, x: float, joint_torque_Nm: float, joint_velocity_rad_s: float) -> float:
        """Start at path parameter ``x`` with the current sensor readings; return the estimate.

        ``joint_torque_Nm`` is accepted for symmetry with `step`; the first estimate does not
        depend on it (``zero``) or is ``f(x)`` (``offset``).
        """
        need = self.reference.scalar(x)[0]
        self.estimate_Nm = need if self.initialization == "offset" else 0.0
        self._momentum = self._momentum_at(x, joint_velocity_rad_s)
        self._need = need
        return self.estimate_Nm

    def step(self, x: float, joint_torque_Nm: float, joint_velocity_rad_s: float) -> float:
        """Advance one control period with the new readings; return ``τ̂_ast`` [N·m]."""
        need = self.reference.scalar(x)[0]
        momentum = self._momentum_at(x, joint_velocity_rad_s)
        rate = (momentum - self._momentum) / self.period_s
        drive = rate - joint_torque_Nm + 0.5 * (need + self._need)
        self.estimate_Nm = self._decay * self.estimate_Nm + (1.0 - self._decay) * drive
        self._momentum, self._need = momentum, need
        return self.estimate_Nm
