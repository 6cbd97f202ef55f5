"""The motion as one curve ``θ(x)``, ``x ∈ [0, 1]`` (METHOD.md Chapter 4.2, Fig. 4.1).

``x`` is the sample time normalized over the trajectory, so that a hold (a posture kept for a
while) is a stretch of ``x`` over which ``θ`` stays put, and a lift followed by a lowering is one
curve that passes the same postures twice. The interpolant is a cubic spline per joint, so
``θ'(x)`` and ``θ''(x)`` are continuous.
"""

from __future__ import annotations

import bisect

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from exobench.motion.trajectory import JointTrajectory

FloatArray = NDArray[np.float64]


class JointPath:
    """``θ(x)`` through a trajectory's samples.

    Args:
        trajectory: The samples.
        joints: The joints to follow (all of the trajectory's when omitted).
        boundary: Spline end conditions (``"not-a-knot"``, ``"natural"`` or ``"clamped"``).
    """

    def __init__(
        self,
        trajectory: JointTrajectory,
        joints: tuple[str, ...] | None = None,
        boundary: str = "not-a-knot",
    ) -> None:
        self.trajectory = trajectory
        self.joint_names = tuple(joints) if joints is not None else trajectory.joint_names
        times = np.asarray(trajectory.times_s, dtype=float)
        self.x_samples = (times - times[0]) / (times[-1] - times[0])
        self.samples = trajectory.columns(self.joint_names)
        self._spline = CubicSpline(self.x_samples, self.samples, axis=0, bc_type=boundary)
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)
        # Per interval, (joints x 4) cubic coefficients: θ = c @ (d³, d², d, 1).
        self._c = np.ascontiguousarray(np.asarray(self._spline.c).transpose(1, 2, 0))
        self._grid = [float(v) for v in self.x_samples]
        start = times[0]
        span = times[-1] - times[0]
        self.phases = tuple(
            (name, (t0 - start) / span, (t1 - start) / span) for name, t0, t1 in trajectory.phases
        )

    @property
    def duration_s(self) -> float:
        """Duration of the sampled motion [s]; replayed as sampled, ``dx/dt = 1 / duration``."""
        return self.trajectory.duration_s

    def position(self, x: float | FloatArray) -> FloatArray:
        """``θ(x)`` [rad]; ``x`` is clipped to [0, 1]."""
        return np.asarray(self._spline(np.clip(x, 0.0, 1.0)), dtype=float)

    def position_at(self, x: float) -> FloatArray:
        """``θ(x)`` at one ``x`` without a SciPy call (for control loops) [rad]."""
        x = min(max(x, 0.0), 1.0)
        grid = self._grid
        i = min(max(bisect.bisect_right(grid, x) - 1, 0), len(grid) - 2)
        d = x - grid[i]
        return np.asarray(self._c[i] @ np.array((d * d * d, d * d, d, 1.0)), dtype=float)

    def velocity(self, x: float | FloatArray) -> FloatArray:
        """``θ'(x) = dθ/dx`` [rad]."""
        return np.asarray(self._d1(np.clip(x, 0.0, 1.0)), dtype=float)

    def acceleration(self, x: float | FloatArray) -> FloatArray:
        """``θ''(x) = d²θ/dx²`` [rad]."""
        return np.asarray(self._d2(np.clip(x, 0.0, 1.0)), dtype=float)

    def phase_at(self, x: float) -> str | None:
        """The name of the phase containing ``x`` (None outside every phase)."""
        for name, start, end in self.phases:
            if start <= x <= end:
                return name
        return None
