"""Ground truth of the simulated world, logged every physics step, never shown to controllers."""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

TRUTH_COLUMNS = (
    "time_s",
    "base_x_m",
    "base_y_m",
    "base_z_m",
    "base_qw",
    "base_qx",
    "base_qy",
    "base_qz",
    "com_x_m",
    "com_y_m",
    "com_z_m",
    "right_contact_fx_N",
    "right_contact_fy_N",
    "right_contact_fz_N",
    "left_contact_fx_N",
    "left_contact_fy_N",
    "left_contact_fz_N",
)


def sole_contact_forces(
    model: mujoco.MjModel, data: mujoco.MjData, sole_geoms: dict[str, int]
) -> dict[str, FloatArray]:
    """Total contact force on each sole, in world axes [N] (what the floor exerts on the foot).

    Computed contact by contact from the constraint solver's forces (``mj_contactForce``),
    independently of the F/T sensor model. Slow in Python (one call per contact): use it to
    check, and `GroundTruthLog` (which reads MuJoCo's per-body contact wrench) to log.

    Args:
        model: The MuJoCo model.
        data: The MuJoCo data after a step.
        sole_geoms: Geom id of each sole.

    Returns:
        The force on each sole.
    """
    forces = {side: np.zeros(3) for side in sole_geoms}
    side_of = {geom: side for side, geom in sole_geoms.items()}
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        side = side_of.get(contact.geom2, side_of.get(contact.geom1))
        if side is None:
            continue
        mujoco.mj_contactForce(model, data, i, wrench)
        # mj_contactForce gives the force of geom1 on geom2 in the contact frame (rows = axes).
        world = contact.frame.reshape(3, 3).T @ wrench[:3]
        forces[side] += world if contact.geom2 == sole_geoms[side] else -world
    return forces


class RowLog:
    """Rows of named float columns in a growing preallocated buffer.

    Args:
        columns: The column names.
    """

    def __init__(self, columns: list[str] | tuple[str, ...]) -> None:
        self.columns = tuple(columns)
        self._buffer = np.zeros((1024, len(self.columns)))
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def next_row(self) -> FloatArray:
        """A view of the next row to fill (it counts as appended)."""
        buffer, first = self.reserve(1)
        row: FloatArray = buffer[first]
        return row

    def reserve(self, rows: int) -> tuple[FloatArray, int]:
        """Count ``rows`` more rows as appended, for compiled code to fill.

        Returns:
            The buffer (valid until the next append) and the index of the first reserved row.
        """
        first = self._n
        while self._n + rows > self._buffer.shape[0]:
            self._buffer = np.vstack([self._buffer, np.zeros_like(self._buffer)])
        self._n += rows
        return self._buffer, first

    def append(self, values: FloatArray) -> None:
        """Append one row."""
        self.next_row()[:] = values

    def as_array(self) -> FloatArray:
        """All rows as a (rows x columns) array (a copy)."""
        return self._buffer[: self._n].copy()

    def column(self, name: str) -> FloatArray:
        """One column over time."""
        return self._buffer[: self._n, self.columns.index(name)].copy()


class GroundTruthLog(RowLog):
    """Rows of `TRUTH_COLUMNS`, one per physics step.

    The contact force on each sole is the force part of MuJoCo's external wrench on the sole
    plate body (``cfrc_ext``, the solver's contact forces gathered per body by
    ``mj_rnePostConstraint``), in world axes.

    Args:
        model: The MuJoCo model.
        root_body: The robot's root body.
        sole_geoms: Geom id of each sole.
        free_joint: Whether the base pose is ``qpos[:7]``.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        root_body: int,
        sole_geoms: dict[str, int],
        free_joint: bool,
    ) -> None:
        super().__init__(TRUTH_COLUMNS)
        self._root = root_body
        self._free = free_joint
        self._plates = [int(model.geom_bodyid[sole_geoms[s]]) for s in ("right", "left")]

    @property
    def root_body(self) -> int:
        """The body whose pose is logged when the base is fixed."""
        return self._root

    @property
    def plate_bodies(self) -> tuple[int, int]:
        """The right and the left sole plate's body, whose contact forces are logged."""
        return self._plates[0], self._plates[1]

    def record(self, data: mujoco.MjData, time_s: float, base_qpos: FloatArray | None) -> None:
        """Append one row.

        Args:
            data: MuJoCo data whose derived quantities (CoM, contact wrenches) are those of the
                state at ``time_s``, as ``mj_step`` leaves them for the state it started from.
            time_s: Time of that state [s].
            base_qpos: Free-joint ``qpos[:7]`` of that state (None for a fixed base).
        """
        row = self.next_row()
        row[0] = time_s
        if self._free and base_qpos is not None:
            row[1:8] = base_qpos
        else:
            row[1:4] = data.xpos[self._root]
            row[4:8] = data.xquat[self._root]
        row[8:11] = data.subtree_com[self._root]
        row[11:14] = data.cfrc_ext[self._plates[0], 3:]
        row[14:17] = data.cfrc_ext[self._plates[1], 3:]
