"""`contact_observability`: which contact unknowns the robot's own sensors can tell apart.

The momentum observer's residual is the generalized force of every external contact
(METHOD.md Chapter 3.1 and 3.3, several contacts):

    r = Σ_c (J_c,pᵀ F_c + J_c,ωᵀ M_c),

``J_c,p`` the Jacobian of contact ``c``'s point and ``J_c,ω`` its link's angular Jacobian (world
axes, Pinocchio's velocity convention). A contact hypothesis is a set of unknowns: a force
``F_c`` [N] (3), a moment ``M_c`` [N·m] (3) where a strapped frame presses through several
anchors (a wrench), and two surface coordinates ``s`` [m] where the point is searched on the
link's surface rather than known. Moving the point by ``s t`` along a tangent ``t`` adds the
moment ``(t × F_c) s`` on the link, so the residual's derivative along ``s`` is
``J_c,ωᵀ (t × F_c)``. Stacked, these derivatives are the observation Jacobian ``A`` (rows ×
unknowns) of the hypothesis at a state; its rank says how many of the unknowns the residual
pins down, whatever the noise and however the fit is solved. A hypothesis with more unknowns
than rank has directions ``A δ = 0``: changes of the forces (and points) that no joint torque,
foot sensor or IMU reading can see. `Observability.unobservable` names them.

The worn lumbar device is the case in point: the back frame's wrench (6) and the two cuffs'
forces (3 each) at their fitted anchors are 12 unknowns against the 15 loaded rows (the base's
6, the waist's 3, each hip's 3): rank 12, every unknown seen. With the cuffs' points searched on
the thighs' surfaces (2 more each) the unknowns are 16 and the rank at most 15; the direction
left blind is a vertical force moved between the trunk and the thighs, the cuffs sliding along
the thighs to keep the hips' moments (docs/contact.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.attachment_forces import point_jacobian
from exobench.estimation.contact.surface_samples import tangent_basis
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

_AXES = "xyz"


@dataclass(frozen=True)
class ContactUnknowns:
    """One contact of a hypothesis, as the unknowns a residual fit solves for.

    Attributes:
        name: What to call it (``cuff_right``, ``back_frame``).
        link: The robot link it is on (its frame's name).
        point_m: Where it acts, world axes [m] (a wrench's reference point).
        force_N: Its force there, world axes [N]: where the point is searched, the
            derivative along the surface depends on it (the hypothesis is linearized there).
        moment: Whether it carries a moment too (a frame strapped through several anchors).
        surface_normal: The link surface's normal at the point, world axes; given, the point
            is searched on the surface (two unknown coordinates in its tangent plane).
    """

    name: str
    link: str
    point_m: FloatArray
    force_N: FloatArray
    moment: bool = False
    surface_normal: FloatArray | None = None

    def labels(self) -> list[str]:
        """The unknowns' names, in `observation_jacobian`'s column order."""
        labels = [f"{self.name} F{a}" for a in _AXES]
        if self.moment:
            labels += [f"{self.name} M{a}" for a in _AXES]
        if self.surface_normal is not None:
            labels += [f"{self.name} s1", f"{self.name} s2"]
        return labels


@dataclass(frozen=True)
class Observability:
    """What a contact hypothesis's residual rows can tell at one state.

    Attributes:
        unknowns: The unknowns' names (`ContactUnknowns.labels`, contact by contact).
        loaded_rows: How many residual rows any unknown moves [-].
        rank: The observation Jacobian's rank [-].
        singular_values: Its singular values, one per unknown, largest first (zeros where
            the loaded rows are fewer than the unknowns), with the unknowns in the units of
            `observation_jacobian`'s scales (rows whitened when weights are given) [-].
        null_directions: (unknowns - rank) x unknowns: unit combinations of the unknowns
            (in those units) the residual does not see.
    """

    unknowns: tuple[str, ...]
    loaded_rows: int
    rank: int
    singular_values: FloatArray
    null_directions: FloatArray

    @property
    def observable(self) -> bool:
        """Whether every unknown is pinned down (full column rank)."""
        return self.rank == len(self.unknowns)

    def unobservable(self, share: float = 0.1) -> list[dict[str, float]]:
        """Each blind direction's main unknowns: those with at least ``share`` of its largest.

        Returns:
            Per null direction, ``{unknown: coefficient}``, signed, the largest positive.
        """
        said = []
        for direction in self.null_directions:
            top = float(np.max(np.abs(direction)))
            sign = 1.0 if direction[int(np.argmax(np.abs(direction)))] > 0 else -1.0
            said.append(
                {
                    name: round(sign * float(value), 3)
                    for name, value in zip(self.unknowns, direction, strict=True)
                    if abs(value) >= share * top
                }
            )
        return said

    def as_json(self) -> dict[str, object]:
        """The figures for a run's summary."""
        return {
            "unknowns": len(self.unknowns),
            "loaded_rows": self.loaded_rows,
            "rank": self.rank,
            "observable": self.observable,
            "smallest_singular_value": float(self.singular_values[-1])
            if self.singular_values.size
            else 0.0,
            "unobservable": self.unobservable(),
        }


POINT_SCALE_M = 0.01
"""A surface coordinate's unit in `observation_jacobian` [m]: 1 cm, so that its columns weigh
about as much as a newton's in the singular values."""


def observation_jacobian(
    robot: RobotModel, data: pin.Data, q: FloatArray, contacts: Sequence[ContactUnknowns]
) -> tuple[FloatArray, list[str]]:
    """The residual's derivative with respect to a hypothesis's unknowns (see the module).

    Columns in each contact's order: force [per N], moment [per N·m], surface coordinates
    [per `POINT_SCALE_M`].

    Args:
        robot: The robot model.
        data: Its data (kinematics and Jacobians are computed at ``q``).
        q: The configuration.
        contacts: The hypothesis.

    Returns:
        The (nv x unknowns) Jacobian and the unknowns' names.

    Raises:
        InvalidParameterError: If a contact's point, force or normal is not a finite 3-vector,
            or its normal is zero.
    """
    model = robot.pinocchio
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    columns: list[FloatArray] = []
    labels: list[str] = []
    for contact in contacts:
        point = _vector(contact.point_m, f"{contact.name}'s point")
        force = _vector(contact.force_N, f"{contact.name}'s force")
        jacobian = point_jacobian(model, data, robot.frame_id(contact.link), point)
        linear, angular = jacobian[:3], jacobian[3:]
        columns.append(linear.T)
        if contact.moment:
            columns.append(angular.T)
        if contact.surface_normal is not None:
            normal = _vector(contact.surface_normal, f"{contact.name}'s normal")
            length = float(np.linalg.norm(normal))
            if length == 0.0:
                raise InvalidParameterError(f"{contact.name}'s surface normal must not be zero")
            tangents = np.vstack(tangent_basis(normal / length))
            # d r / d s = J_ωᵀ (t × F): the point's shift adds that moment on the link.
            columns.append(angular.T @ np.cross(tangents, force).T * POINT_SCALE_M)
        labels += contact.labels()
    if not columns:
        return np.zeros((model.nv, 0)), labels
    return np.hstack(columns), labels


def contact_observability(
    robot: RobotModel,
    data: pin.Data,
    q: FloatArray,
    contacts: Sequence[ContactUnknowns],
    weights: FloatArray | None = None,
    tolerance: float = 1e-9,
) -> Observability:
    """How many of a hypothesis's unknowns the residual pins down at ``q``, and which not.

    Args:
        robot: The robot model.
        data: Its data.
        q: The configuration.
        contacts: The hypothesis.
        weights: Each residual row's whitening weight (`residual_weights`), so that the
            singular values are in noise units; None leaves the rows in N and N·m.
        tolerance: A singular value below ``tolerance`` times the largest counts as zero [-].

    Returns:
        The rank, the singular values and the blind directions.

    Raises:
        InvalidParameterError: If the weights are not one finite positive value per row.
    """
    jacobian, labels = observation_jacobian(robot, data, q, contacts)
    if weights is not None:
        weights = np.asarray(weights, dtype=float)
        if weights.shape != (jacobian.shape[0],) or not np.all(
            np.isfinite(weights) & (weights > 0)
        ):
            raise InvalidParameterError(
                f"the weights need {jacobian.shape[0]} finite positive values, got shape "
                f"{weights.shape}"
            )
        jacobian = jacobian * weights[:, None]
    loaded = np.abs(jacobian).max(axis=1, initial=0.0) > 0.0
    unknowns = jacobian.shape[1]
    if unknowns == 0:
        return Observability((), int(loaded.sum()), 0, np.zeros(0), np.zeros((0, 0)))
    _, values, right = np.linalg.svd(jacobian[loaded], full_matrices=True)
    # Fewer loaded rows than unknowns: the missing singular values are zeros.
    values = np.concatenate([values, np.zeros(unknowns - values.size)])
    largest = float(values[0]) if values.size else 0.0
    rank = int(np.sum(values > tolerance * largest)) if largest > 0.0 else 0
    return Observability(
        unknowns=tuple(labels),
        loaded_rows=int(loaded.sum()),
        rank=rank,
        singular_values=np.asarray(values, dtype=float),
        null_directions=np.asarray(right[rank:], dtype=float),
    )


def _vector(value: FloatArray, what: str) -> FloatArray:
    """A finite 3-vector, or a clear error."""
    vector = np.asarray(value, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise InvalidParameterError(f"{what} must be 3 finite values, got {value!r}")
    return vector
