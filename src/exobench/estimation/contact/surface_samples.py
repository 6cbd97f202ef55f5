"""`LinkSurfaceSamples`: contact hypotheses on the links' surfaces, and their batched screening.

A contact is a pure force at a point of a link's surface. For a point ``p`` fixed in the frame
of the link's joint, the force ``f`` (joint axes) gives the generalized force
``τ = Jᵀ [f; p × f] = (E(p) J)ᵀ f`` with ``J`` the joint's LOCAL Jacobian (6 × nv) and
``E(p) = [I, −[p]×]`` (3 × 6). Which point of which link explains a residual ``τ̂`` best is the
contact particle filter's question (Manuelli & Tedrake, IROS 2016). Here every link's surface is
sampled once (evenly, by area) and, per reading, the least-squares force of every sample is
solved in one batch: with ``P = J W`` (the rows whitened by ``W``) and ``G = P Pᵀ``, ``h = P τ̂``,
each sample's normal equations are ``A = E G Eᵀ`` (linear in ``G``: one matrix product for all
samples) and ``b = E h``. Its cost is ``|τ̂|² − bᵀ A⁻¹ b``; a sample whose force does not push
into its surface (outside the friction cone) is refused.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import trimesh
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_point import ContactKind, LinkMeshes
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

CONE_EDGES = 4
"""Edges of the pyramid that stands for a friction cone."""

SAMPLE_SEED = 0
"""Seed of the surface sampling: the same robot gives the same hypotheses."""


def skew_rows(vectors: FloatArray) -> FloatArray:
    """``[v]×`` for each row of an (n x 3) array: (n x 3 x 3)."""
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    zero = np.zeros_like(x)
    return np.stack(
        [np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)],
        -2,
    )


def cross3(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a × b`` of two 3-vectors (``np.cross`` costs tens of microseconds on them)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def tangent_basis(axis: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit vectors that make a right-handed frame with the unit ``axis``."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = cross3(axis, helper)
    u /= np.linalg.norm(u)
    return u, cross3(axis, u)


def point_selector(points: FloatArray) -> FloatArray:
    """``E(p) = [I, −[p]×]`` for each point (n x 3 x 6): the point's rows of a joint's twist."""
    identity = np.broadcast_to(np.eye(3), (*points.shape[:-1], 3, 3))
    return np.concatenate([identity, -skew_rows(points)], axis=-1)


def friction_cone_generators(
    normal: FloatArray, friction: float, edges: int, kind: ContactKind
) -> FloatArray:
    """Unit edges (edges x 3) of the pyramid that approximates a contact's friction cone.

    Args:
        normal: The surface's outward normal.
        friction: The cone's half-angle tangent (the friction coefficient) [-].
        edges: Number of edges.
        kind: ``push`` (the force points into the surface) or ``pull`` (out of it).
    """
    axis = -normal if kind == "push" else normal
    u, w = tangent_basis(axis)
    angles = 2.0 * np.pi * np.arange(edges) / edges
    rays = axis[None] + friction * (np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * w)
    return np.asarray(rays / np.linalg.norm(rays, axis=1, keepdims=True))


@dataclass(frozen=True)
class SurfaceHypothesis:
    """A contact hypothesis: a point of a link's surface.

    Attributes:
        joint: The joint whose frame carries the link (Pinocchio's index).
        point: The point, in that frame [m].
        normal: The surface's outward normal there, in that frame [-].
        selector: ``E(p)`` (3 x 6), the point's rows of the joint's twist.
        generators: The friction cone's edges (edges x 3), in the joint's frame.
    """

    joint: int
    point: FloatArray
    normal: FloatArray
    selector: FloatArray
    generators: FloatArray

    @classmethod
    def at(
        cls, joint: int, point: FloatArray, normal: FloatArray, friction: float, kind: ContactKind
    ) -> SurfaceHypothesis:
        """The hypothesis at a point, its cone's edges computed once."""
        point = np.asarray(point, dtype=float)
        normal = np.asarray(normal, dtype=float)
        generators = friction_cone_generators(normal, friction, CONE_EDGES, kind)
        x, y, z = point
        selector = np.array(
            [[1.0, 0.0, 0.0, 0.0, z, -y], [0.0, 1.0, 0.0, -z, 0.0, x], [0.0, 0.0, 1.0, y, -x, 0.0]]
        )
        return cls(joint, point, normal, selector, generators)


@dataclass(frozen=True)
class ScreenedPoint:
    """The best sample of one link for a residual.

    Attributes:
        cost: What of the whitened residual its least-squares force leaves [-].
        hypothesis: The sample.
    """

    cost: float
    hypothesis: SurfaceHypothesis


def _even_samples(mesh: trimesh.Trimesh, count: int) -> tuple[FloatArray, NDArray[np.int64]]:
    """``count`` points spread evenly on a mesh (fewer on a small link), and their faces.

    trimesh logs a warning when the spacing leaves fewer points than asked, which a small
    link's mesh always does; fewer is expected here (`LinkSurfaceSamples`), so the warning
    is not passed on to the user's terminal.
    """
    logger = logging.getLogger("trimesh")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        points, faces = trimesh.sample.sample_surface_even(mesh, count, seed=SAMPLE_SEED)
    finally:
        logger.setLevel(level)
    return np.asarray(points, dtype=float), np.asarray(faces, dtype=np.int64)


class LinkSurfaceSamples:
    """Evenly spread points on each candidate link's surface, in its joint's frame.

    Args:
        robot: The robot model.
        meshes: Its link meshes.
        links: The links a contact may be on.
        per_link: Samples per link (about; trimesh's even sampling may give fewer).

    Raises:
        InvalidParameterError: If a link has no mesh.
    """

    def __init__(
        self, robot: RobotModel, meshes: LinkMeshes, links: Sequence[str], per_link: int
    ) -> None:
        model = robot.pinocchio
        self.robot = robot
        self.meshes = meshes
        self.joints: list[int] = []
        self.links: dict[int, str] = {}
        self.points: dict[int, FloatArray] = {}
        self.normals: dict[int, FloatArray] = {}
        self.spacing_m: dict[int, float] = {}
        """Each link's mean distance between neighbouring samples [m]."""
        self._selectors: dict[int, FloatArray] = {}
        self._gram_maps: dict[int, FloatArray] = {}
        for link in links:
            joint = int(model.frames[robot.frame_id(link)].parentJoint)
            mesh = meshes.joint_mesh(joint)
            if mesh is None:
                raise InvalidParameterError(f"link {link} has no mesh to place contacts on")
            if joint in self.links:
                continue
            points, faces = _even_samples(mesh, per_link)
            selector = point_selector(points)
            self.joints.append(joint)
            self.links[joint] = link
            self.points[joint] = points
            self.normals[joint] = np.asarray(mesh.face_normals[faces], dtype=float)
            self.spacing_m[joint] = float(np.sqrt(mesh.area / max(len(points), 1)))
            self._selectors[joint] = selector
            # A = E G Eᵀ is linear in G: A[n].ravel() = gram_map[n] @ G.ravel().
            self._gram_maps[joint] = np.einsum("nia,njb->nijab", selector, selector).reshape(
                len(points), 9, 36
            )

    def screen(
        self,
        joint: int,
        jacobian: FloatArray,
        residual: FloatArray,
        friction: float,
        kind: ContactKind,
        ridge: float,
    ) -> ScreenedPoint | None:
        """The sample of one link whose least-squares force best explains the residual.

        Args:
            joint: The link's joint.
            jacobian: Its LOCAL Jacobian, whitened (and with the columns of contacts already
                placed projected out) (6 x nv).
            residual: The whitened residual (the same projection) (nv).
            friction: The cone's half-angle tangent [-].
            kind: ``push`` or ``pull``.
            ridge: Weight of ``|f|²`` against the residual (keeps near-parallel hypotheses
                from cancelling each other with large opposite forces).

        Returns:
            The best sample, or None when no sample's force lies in its cone.
        """
        gram = jacobian @ jacobian.T
        moment = jacobian @ residual
        normal_matrix = (self._gram_maps[joint] @ gram.reshape(36)).reshape(-1, 3, 3)
        normal_matrix += ridge * np.eye(3)
        right = self._selectors[joint] @ moment
        force = np.linalg.solve(normal_matrix, right[..., None])[..., 0]
        cost = float(residual @ residual) - np.einsum("ni,ni->n", right, force)
        magnitude = np.maximum(np.linalg.norm(force, axis=1), 1e-12)
        facing = np.einsum("ni,ni->n", force, self.normals[joint]) / magnitude
        if kind == "push":
            facing = -facing
        inside = facing > 1.0 / np.sqrt(1.0 + friction**2)
        if not inside.any():
            return None
        cost = np.where(inside, cost, np.inf)
        best = int(np.argmin(cost))
        hypothesis = SurfaceHypothesis.at(
            joint, self.points[joint][best], self.normals[joint][best], friction, kind
        )
        return ScreenedPoint(float(cost[best]), hypothesis)

    def nearest_on_line(
        self,
        joint: int,
        origin: FloatArray,
        direction: FloatArray,
        kind: ContactKind,
        spacing_m: float,
    ) -> int | None:
        """The sample a line of action meets on the contact's side, by the samples alone.

        Among the samples within ``spacing_m`` of the line whose normal opposes the force (a
        push) or follows it (a pull), the first along it (a push) or the last (a pull): the
        mesh's own crossing to about a sample's spacing, without a ray query.

        Args:
            joint: The link's joint.
            origin: A point of the line, the joint's frame [m].
            direction: Its unit direction (the force's) [-].
            kind: ``push`` or ``pull``.
            spacing_m: How far from the line a sample may be [m].

        Returns:
            The sample's index, or None when no sample is near the line on that side.
        """
        offset = self.points[joint] - origin
        along = offset @ direction
        off_line = offset - along[:, None] * direction
        facing = self.normals[joint] @ direction
        near = np.einsum("ni,ni->n", off_line, off_line) < spacing_m**2
        near &= facing < 0.0 if kind == "push" else facing > 0.0
        if not near.any():
            return None
        candidates = np.flatnonzero(near)
        pick = np.argmin(along[candidates]) if kind == "push" else np.argmax(along[candidates])
        return int(candidates[pick])


def joint_jacobians(
    robot: RobotModel, data: pin.Data, q: FloatArray, joints: Sequence[int]
) -> dict[int, FloatArray]:
    """Each joint's LOCAL Jacobian (6 x nv) at ``q`` (placements updated in ``data``)."""
    model = robot.pinocchio
    pin.computeJointJacobians(model, data, q)
    return {
        j: np.asarray(pin.getJointJacobian(model, data, j, pin.ReferenceFrame.LOCAL))
        for j in joints
    }
