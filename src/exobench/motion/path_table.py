"""A function of the path parameter, tabulated on a grid and splined (C²)."""

from __future__ import annotations

import bisect

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

FloatArray = NDArray[np.float64]


class PathTable:
    """Values of some joints along the path (torques [N·m], inertias [kg·m²], ...).

    Args:
        joints: The joints, one column each.
        x_grid: Path parameters of the table, increasing in [0, 1].
        values: (grid x joints) values.
    """

    def __init__(self, joints: tuple[str, ...], x_grid: FloatArray, values: FloatArray) -> None:
        self.joints = joints
        self.x_grid = np.asarray(x_grid, dtype=float)
        self.values = np.asarray(values, dtype=float).reshape(self.x_grid.size, len(joints))
        self._spline = CubicSpline(self.x_grid, self.values, axis=0)
        self._slope = self._spline.derivative(1)
        # Scalar evaluation in the control loop: the grid and the per-interval cubic
        # coefficients as Python floats (NumPy's per-call overhead exceeds the arithmetic).
        c = np.asarray(self._spline.c)  # (4, intervals, columns)
        self._grid = [float(v) for v in self.x_grid]
        self._coefficients = [
            [tuple(float(c[k, i, j]) for k in range(4)) for i in range(c.shape[1])]
            for j in range(c.shape[2])
        ]

    def value(self, x: float | FloatArray) -> FloatArray:
        """The value at ``x`` (clipped to [0, 1])."""
        return np.asarray(self._spline(np.clip(x, 0.0, 1.0)), dtype=float)

    def slope(self, x: float | FloatArray) -> FloatArray:
        """The derivative with respect to ``x``."""
        return np.asarray(self._slope(np.clip(x, 0.0, 1.0)), dtype=float)

    def scalar(self, x: float, column: int = 0) -> tuple[float, float]:
        """Value and slope of one column at one ``x``, cheaply (no SciPy call) for control loops."""
        x = min(max(x, 0.0), 1.0)
        grid = self._grid
        i = min(max(bisect.bisect_right(grid, x) - 1, 0), len(grid) - 2)
        d = x - grid[i]
        c3, c2, c1, c0 = self._coefficients[column][i]
        return ((c3 * d + c2) * d + c1) * d + c0, (3.0 * c3 * d + 2.0 * c2) * d + c1

    def peak_abs(self) -> FloatArray:
        """Largest absolute value over the table, per column."""
        return np.asarray(np.abs(self.values).max(axis=0), dtype=float)
