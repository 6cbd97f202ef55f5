"""The recording's vertical: laboratories record z-up or y-up (OpenSim's TRC convention).

The retargeting works z-up. `to_z_up` turns a recording whose vertical is another axis by the
proper rotation that takes that axis to +z (a quarter or half turn about a lab axis), and
`check_upright` refuses a recording whose trunk markers are not well above its leg markers
(`TRUNK_ABOVE_LEGS_M`; a person standing, stooping or seated has them 0.3–0.8 m apart): a wrong
vertical would otherwise become a person lying on the floor and a confident verdict about it.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from exobench.errors import RetargetError

FloatArray = NDArray[np.float64]

TRUNK_ABOVE_LEGS_M = 0.15
"""How far the trunk markers' median height must be above the leg markers' [m]."""

UpAxis = Literal["x", "y", "z", "-x", "-y", "-z"]

_TO_Z_UP: dict[str, FloatArray] = {
    "z": np.eye(3),
    "-z": np.diag([1.0, -1.0, -1.0]),  # half turn about x
    "y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),  # +90° about x
    "-y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),  # −90° about x
    "x": np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),  # −90° about y
    "-x": np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),  # +90° about y
}


def to_z_up(positions_m: FloatArray, up: UpAxis) -> FloatArray:
    """Positions (… x 3) [m] with the recording's ``up`` axis turned to +z."""
    rotation = _TO_Z_UP[up]
    turned: FloatArray = np.asarray(positions_m, dtype=float) @ rotation.T
    return turned


def check_upright(positions_m: FloatArray, on_leg: list[bool], on_trunk: list[bool]) -> None:
    """Refuse a recording whose trunk markers are not, over the trial, above its leg markers.

    Args:
        positions_m: (frames x markers x 3) positions, z up [m].
        on_leg: Whether each marker is on a leg.
        on_trunk: Whether each marker is on the trunk.

    Raises:
        RetargetError: If the trunk's median height is not `TRUNK_ABOVE_LEGS_M` above the legs'.
    """
    legs, trunk = np.asarray(on_leg, dtype=bool), np.asarray(on_trunk, dtype=bool)
    if not legs.any() or not trunk.any():
        return
    leg_height = float(np.nanmedian(positions_m[:, legs, 2]))
    trunk_height = float(np.nanmedian(positions_m[:, trunk, 2]))
    if trunk_height - leg_height < TRUNK_ABOVE_LEGS_M:
        raise RetargetError(
            f"the recording's trunk markers are not above its leg markers along z (median "
            f"heights {trunk_height:.2f} m and {leg_height:.2f} m): its vertical is not z",
            hint="set the recording's up axis (retarget's up_axis or --up-axis; y for TRC files "
            "written OpenSim's way)",
        )
