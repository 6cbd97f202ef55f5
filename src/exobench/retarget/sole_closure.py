"""`replant_soles`: the legs' loops closed again after their joint angles were filtered.

Both soles on the floor close a loop through the legs. Filtering the joint angles one by one
(the feasibility stage's output smoothing) does not keep it closed: with the base placed from
the anchor sole, the other sole drifts by what its leg's filtered angles leave open (2.6 mm on
Talos's stoop, more than the 2 mm a planted sole may slip). Each other leg is solved again, by
a few Newton steps on its own joints, to put its sole back where it is planted.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.retarget.support_mask import support_mask
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

_TOLERANCE = 1e-10
"""Sole placement error at which a leg counts as closed [m or rad]."""

_DAMPING = 1e-3
"""Levenberg damping of a leg's Newton step [m²/rad²]: a direction in which the sole moves
less than about 3 cm per radian of the leg's joints (up and down, the leg nearly stretched) is
left mostly as it is; along the floor (0.3–0.5 m/rad) the step is exact."""


def replant_soles(
    robot: RobotModel,
    q: FloatArray,
    soles: dict[str, pin.SE3],
    anchor: str,
    data: pin.Data | None = None,
    iterations: int = 6,
) -> FloatArray:
    """The configuration with every sole but the anchor's moved back onto its placement.

    Only the joints that carry each such sole move (its leg), within their limits; the base and
    the other joints keep their values.

    Args:
        robot: A free-flyer robot model.
        q: The configuration (its base placed from the anchor sole).
        soles: Where each sole is planted, by side.
        anchor: The side whose sole placed the base.
        data: Model data to work in (None: a new one).
        iterations: Newton steps per leg at most.

    Returns:
        The corrected configuration.
    """
    model = robot.pinocchio
    data = data if data is not None else robot.create_data()
    out = np.array(q, dtype=float)
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for side, target in soles.items():
        if side == anchor:
            continue
        frame = robot.frame_id(f"{side}_sole")
        columns = np.flatnonzero(support_mask(model, model.frames[frame].parentJoint)[6:]) + 6
        error = _sole_error(model, data, out, frame, target)
        for _ in range(iterations):
            if np.max(np.abs(error)) < _TOLERANCE:
                break
            jacobian = pin.computeFrameJacobian(model, data, out, frame, pin.ReferenceFrame.LOCAL)
            leg = jacobian[:, columns]
            # Damped: near its stretched singularity (a stoop's straight knee) a leg would turn
            # its knee by 0.01 rad for a tenth of a millimetre up or down, and the ZMP, from the
            # angles' second differences, would see that noise.
            normal = leg.T @ leg + _DAMPING * np.eye(columns.size)
            step = np.zeros(model.nv)
            step[columns] = np.linalg.solve(normal, leg.T @ error)
            trial = pin.integrate(model, out, step)
            trial[7:] = np.clip(trial[7:], lower[7:], upper[7:])
            trial_error = _sole_error(model, data, trial, frame, target)
            if np.linalg.norm(trial_error) >= np.linalg.norm(error):
                break
            out, error = trial, trial_error
    return out


def _sole_error(
    model: pin.Model, data: pin.Data, q: FloatArray, frame: int, target: pin.SE3
) -> FloatArray:
    """The motion from the sole's placement to its target, in the sole's frame [m, rad]."""
    pin.framesForwardKinematics(model, data, q)
    return np.asarray(pin.log6(data.oMf[frame].actInv(target)).vector)
