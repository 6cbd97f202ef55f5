"""The vector field of the x–τ interaction plane (METHOD.md Chapter 5, Eq. 5.9), as designed here.

The curve is ``a_i = (x_i, η_i)`` with ``η = (f_trg − τ_lo) / (τ_hi − τ_lo)`` the normalized
reference torque of the whole sequence (lift, hold, lower): it need not be one-to-one, the same
posture recurs. At the state ``c = (x, η̂)``, ``η̂`` the normalized observed assist, the nearest
curve point ``a_i`` is found with a k-d tree (``O(log n)``) in the metric ``(w_x x, η)``; the
weight ``w_x`` keeps the nearest point at the robot's place in the sequence, so that a state off
the curve is never attracted to another part of the sequence (with ``w_x = 1`` a robot bent and
unassisted would be "nearest" to the upright part of the curve and lift on its own).

``V(c) = attraction + flow``:
- attraction ``K_a SR(η'_i) (η_i − η̂)``, ``SR(a) = a / (a² + k)``: the torque mismatch at the
  nearest point turned into a step along ``x``, the way the device pushes the body (see
  `TorqueTrackingController` for the sign: over-support straightens, under-support bends);
  ``η'_i`` is the curve's slope over a window, so it does not vanish where the curve only starts
  to move. Where the curve is flat (a hold) there is no attraction.
  The sign of ``SR(η')`` says which way along ``x`` a torque excess moves the body only where the
  reference torque falls as the joint extends, as on the built-in lift. A person's lift need not
  do that: lifting the load off the floor, the hips extend first and the trunk turns nearer the
  horizontal, so the waist needs more torque for a while as it starts to extend. Given the
  assisted joint's path ``θ_a(x)``, the direction is therefore taken from the body's side: a torque
  excess ``τ̂ − f`` accelerates the joint in its own sign, which moves ``x`` in the sign of
  ``(τ̂ − f) θ_a'(x)``, so the attraction is ``K_a |SR(η'_i)| sgn(θ_a'(x_i)) (η̂ − η_i)`` (the
  same as above wherever ``η'`` and ``θ_a'`` have opposite signs).
- flow ``K_f t_i``, ``t_i`` the unit tangent at ``a_i``: it carries the state forward through
  holds; on steep parts its x-component ``1/√(1 + η'²)`` is small, so it cannot lift the robot.
The x-component drives ``x``; the η-component is drawn in the field but not used (``η̂`` is
measured, not commanded).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from pykdtree.kdtree import KDTree

from exobench.errors import InvalidParameterError
from exobench.io.config_file import StrictConfig

FloatArray = NDArray[np.float64]


class VectorFieldConfig(StrictConfig):
    """Shape of the vector field.

    Attributes:
        attraction_gain_per_s: ``K_a`` [1/s].
        flow_gain_per_s: ``K_f`` [1/s].
        x_weight: ``w_x`` of the nearest-point metric [-].
        sr_damping: ``k`` of the singularity-robust inverse, normalized units [-].
        slope_window: Half-width of the window over which ``η'`` is taken [-].
    """

    attraction_gain_per_s: float = Field(default=4.0, gt=0)
    flow_gain_per_s: float = Field(default=0.12, ge=0)
    x_weight: float = Field(default=10.0, gt=0)
    sr_damping: float = Field(default=0.05, gt=0)
    slope_window: float = Field(default=0.02, gt=0, lt=0.2)


@dataclass(frozen=True)
class FieldVector:
    """The field at a state.

    Attributes:
        x_rate: ``ẋ`` [1/s].
        eta_rate: The η-component [1/s] (for drawing).
        index: Index of the nearest curve point.
    """

    x_rate: float
    eta_rate: float
    index: int


def _windowed_slope(x: FloatArray, values: FloatArray, window: float) -> FloatArray:
    """``d values / dx`` over ``[x − window, x + window]`` (clipped to [0, 1]) at each point."""
    ahead_x, behind_x = np.minimum(x + window, 1.0), np.maximum(x - window, 0.0)
    rise = np.interp(ahead_x, x, values) - np.interp(behind_x, x, values)
    slope: FloatArray = rise / (ahead_x - behind_x)
    return slope


class VectorField:
    """The field around a reference curve ``f_trg(x)``.

    Args:
        x_grid: Path parameters of the curve points, increasing in [0, 1].
        torque_Nm: ``f_trg`` at those points [N·m].
        config: Gains and metric.
        joint_rad: The assisted joint's ``θ_a`` at those points [rad] (None: the direction of
            the attraction from the sign of ``η'`` alone, as in the thesis).
    """

    def __init__(
        self,
        x_grid: FloatArray,
        torque_Nm: FloatArray,
        config: VectorFieldConfig | None = None,
        joint_rad: FloatArray | None = None,
    ) -> None:
        self.config = config or VectorFieldConfig()
        x = np.asarray(x_grid, dtype=float)
        torque = np.asarray(torque_Nm, dtype=float)
        if x.ndim != 1 or x.size < 3 or torque.shape != x.shape or np.any(np.diff(x) <= 0):
            raise InvalidParameterError("a vector field needs ≥ 3 curve points in increasing x")
        self.x = x
        self.torque_lo = float(torque.min())
        self.torque_hi = float(torque.max())
        span = self.torque_hi - self.torque_lo
        self.span = span if span > 0 else 1.0
        self.eta = (torque - self.torque_lo) / self.span
        w = self.config.slope_window
        self.slope = _windowed_slope(x, self.eta, w)
        step = np.diff(np.column_stack([x, self.eta]), axis=0)
        step = np.vstack([step, step[-1:]])
        self.tangent = step / np.linalg.norm(step, axis=1, keepdims=True)
        self.tree = KDTree(np.column_stack([self.config.x_weight * x, self.eta]))
        k = self.config.sr_damping
        sr = self.slope / (self.slope**2 + k)
        if joint_rad is not None:
            joint = np.asarray(joint_rad, dtype=float)
            if joint.shape != x.shape:
                raise InvalidParameterError("the assisted joint's path needs one angle per point")
            # Over-support (η̂ < η) must move x the way the excess turns the joint: -sgn(θ_a').
            sr = -np.abs(sr) * np.sign(_windowed_slope(x, joint, w))
        self._sr = sr.tolist()
        self._eta = self.eta.tolist()
        self._tangent = self.tangent.tolist()
        self._query = np.zeros((1, 2))

    @property
    def curve_Nm(self) -> FloatArray:
        """The curve's torques ``f_trg`` at its points [N·m]."""
        curve: FloatArray = self.torque_lo + self.eta * self.span
        return curve

    def normalize(self, torque_Nm: float) -> float:
        """``η`` of a torque [-]."""
        return (torque_Nm - self.torque_lo) / self.span

    def at(self, x: float, torque_Nm: float) -> FieldVector:
        """The field at ``(x, τ̂)``."""
        return self.at_index(x, torque_Nm, self.nearest(x, torque_Nm))

    def nearest(self, x: float, torque_Nm: float) -> int:
        """Index of the curve point nearest to ``(x, τ̂)`` in the weighted metric (k-d tree)."""
        query = self._query
        query[0, 0] = self.config.x_weight * x
        query[0, 1] = self.normalize(torque_Nm)
        _, index = self.tree.query(query, k=1)
        return int(index[0])

    def at_index(self, x: float, torque_Nm: float, i: int) -> FieldVector:
        """The field at ``(x, τ̂)`` with ``a_i`` as the nearest curve point."""
        c = self.config
        gap = self._eta[i] - self.normalize(torque_Nm)
        tangent_x, tangent_eta = self._tangent[i]
        x_rate = c.attraction_gain_per_s * self._sr[i] * gap + c.flow_gain_per_s * tangent_x
        eta_rate = c.attraction_gain_per_s * gap + c.flow_gain_per_s * tangent_eta
        return FieldVector(x_rate, eta_rate, i)
