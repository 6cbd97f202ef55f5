"""`PathParameter`: the path coordinate ``x`` that the trackers move, with rate shaping."""

from __future__ import annotations


class PathParameter:
    """``x ∈ [0, 1]`` and its rate ``ẋ``, integrated once per control period.

    ``ẋ[t] = s ẋ[t−1] + (1 − s) ẋ_target``, bounded by ``±v_max``; ``x`` is clipped to [0, 1],
    and at an end a push outwards is absorbed instead of winding up the rate.

    Args:
        period_s: Control period [s].
        smoothing: ``s`` in [0, 1).
        max_speed_per_s: ``v_max`` [1/s].
    """

    def __init__(self, period_s: float, smoothing: float, max_speed_per_s: float) -> None:
        self.period_s = period_s
        self.smoothing = smoothing
        self.max_speed_per_s = max_speed_per_s
        self.x = 0.0
        self.rate = 0.0

    def reset(self, x: float) -> None:
        """Start at ``x`` (clipped), at rest."""
        self.x = min(max(x, 0.0), 1.0)
        self.rate = 0.0

    def advance(self, target_rate_per_s: float) -> float:
        """Take one control period towards ``target_rate_per_s``; return the new ``x``."""
        rate = self.smoothing * self.rate + (1.0 - self.smoothing) * target_rate_per_s
        rate = min(max(rate, -self.max_speed_per_s), self.max_speed_per_s)
        x = self.x + rate * self.period_s
        if x <= 0.0 or x >= 1.0:
            x, rate = min(max(x, 0.0), 1.0), 0.0
        self.x, self.rate = x, rate
        return x
