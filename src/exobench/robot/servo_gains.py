"""The gains of one joint position servo."""

from __future__ import annotations

from pydantic import Field

from exobench.io.config_file import StrictConfig


class ServoGains(StrictConfig):
    """Gains of one joint position servo, ``τ = clip(kp (q_ref − q) − kd q̇, ±effort limit)``.

    Attributes:
        kp_Nm_per_rad: Proportional gain [N·m/rad].
        kd_Nms_per_rad: Derivative gain [N·m·s/rad].
    """

    kp_Nm_per_rad: float = Field(gt=0)
    kd_Nms_per_rad: float = Field(ge=0)
