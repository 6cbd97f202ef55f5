"""`locate_contact_point`: where the line of action meets the link's surface (METHOD.md 3.4).

The line of action crosses a link's mesh where the force enters it and where it leaves. A body
can only be pushed at a surface whose outward normal opposes the force (the pushing side: the
force enters there); a pull (a probe, a strap, a hand that grips) acts where the force leaves
it, its normal along the force. So the kind of contact picks the crossing: the first crossing
along the force that the force enters, for a push; the last it leaves, for a pull. When the line
misses the link's mesh (the link found is the parent of the one touched, its joint blind to the
force's lever), the joined meshes of the link and of its subtree are tried, placed at the
current configuration. Where a weak force's line passes its link by a little, crossing nothing,
`nearest_contact_point` takes the link's surface nearest the line.

The meshes are the robot description's visual meshes (`pinocchio.buildGeomFromUrdf`, read by
trimesh), each in its joint's frame, read once per link.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
import pinocchio as pin
import trimesh
from numpy.typing import NDArray

from exobench.estimation.contact.line_of_action import LineOfAction
from exobench.estimation.contact.ray_crossings import ray_triangle_crossings
from exobench.robot.geometry import load_geometry
from exobench.robot.mesh_file import read_mesh_file
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

ContactKind = Literal["push", "pull"]

RAY_REACH_M = 3.0
"""How far back along the line the ray starts: beyond any humanoid's extent [m]."""


@dataclass(frozen=True)
class ContactPoint:
    """A located contact.

    Attributes:
        link: The link whose surface was hit.
        point_m: The contact point, world axes [m].
        normal: The surface's outward normal there [-].
        on_subtree: Whether the line missed the searched link's mesh and hit one of its
            subtree's (``link`` then names the one hit).
    """

    link: str
    point_m: FloatArray
    normal: FloatArray
    on_subtree: bool


def _primitive_mesh(shape: Any) -> trimesh.Trimesh | None:
    """A URDF ``<box>``, ``<cylinder>`` or ``<sphere>`` as a mesh (None: the shape is a mesh).

    Pinocchio reads them as Coal shapes with ``meshPath`` ``BOX``, ``CYLINDER``, ``SPHERE``.
    """
    name = type(shape).__name__
    if name == "Box":
        box = trimesh.creation.box(extents=2.0 * np.asarray(shape.halfSide))
        return cast(trimesh.Trimesh, box)
    if name == "Cylinder":
        radius, half = float(shape.radius), float(shape.halfLength)
        return cast(trimesh.Trimesh, trimesh.creation.cylinder(radius=radius, height=2.0 * half))
    if name == "Sphere":
        return cast(trimesh.Trimesh, trimesh.creation.icosphere(radius=float(shape.radius)))
    if name == "Capsule":
        radius, half = float(shape.radius), float(shape.halfLength)
        return trimesh.creation.capsule(height=2.0 * half, radius=radius)
    return None


class LinkMeshes:
    """The robot's visual meshes by link, each in its joint's frame (read on first use).

    Args:
        robot: The robot model.

    Raises:
        RobotModelError: If the description has no visual geometry.
    """

    def __init__(self, robot: RobotModel) -> None:
        model = robot.pinocchio
        geometry = load_geometry(robot, pin.GeometryType.VISUAL)
        self.robot = robot
        self._objects: dict[int, list[pin.GeometryObject]] = {}
        for item in geometry.geometryObjects:
            self._objects.setdefault(int(item.parentJoint), []).append(item)
        self._meshes: dict[int, trimesh.Trimesh | None] = {}
        self._triangles: dict[int, MeshTriangles | None] = {}
        self._links = {
            int(frame.parentJoint): str(frame.name)
            for frame in reversed(list(model.frames))
            if frame.type == pin.FrameType.BODY
        }

    def link_of(self, joint: int) -> str:
        """The link a joint carries (its first body frame)."""
        return self._links.get(joint, str(self.robot.pinocchio.names[joint]))

    def joint_mesh(self, joint: int) -> trimesh.Trimesh | None:
        """The meshes a joint carries, joined, in its frame (None: it carries none)."""
        if joint not in self._meshes:
            parts = []
            for item in self._objects.get(joint, []):
                primitive = _primitive_mesh(item.geometry)
                if primitive is not None:
                    primitive.apply_transform(item.placement.homogeneous)
                    parts.append(primitive)
                    continue
                if not item.meshPath:
                    continue
                mesh = read_mesh_file(item.meshPath)
                scale = np.eye(4)
                scale[:3, :3] = np.diag(np.asarray(item.meshScale, dtype=float))
                mesh.apply_transform(item.placement.homogeneous @ scale)
                parts.append(mesh)
            joined = trimesh.util.concatenate(parts) if parts else None
            self._meshes[joint] = cast(trimesh.Trimesh | None, joined)
        return self._meshes[joint]

    def normal_near(self, joint: int, point: FloatArray) -> FloatArray | None:
        """The outward normal of the joint's mesh where it is nearest ``point`` (joint frame).

        Returns:
            The unit normal, or None where the joint carries no mesh.
        """
        mesh = self.joint_mesh(joint)
        if mesh is None:
            return None
        _, _, triangle = mesh.nearest.on_surface(np.asarray(point, dtype=float)[None])
        return np.asarray(mesh.face_normals[int(triangle[0])], dtype=float)

    def joint_triangles(self, joint: int) -> MeshTriangles | None:
        """`joint_mesh`'s triangles and normals as `mesh_crossings` takes them (kept)."""
        if joint not in self._triangles:
            mesh = self.joint_mesh(joint)
            self._triangles[joint] = None if mesh is None else MeshTriangles.of(mesh)
        return self._triangles[joint]


@dataclass(frozen=True)
class MeshTriangles:
    """A mesh's triangles and their outward normals, as plain arrays.

    Read from the mesh once: trimesh checks its cache's hashes on every property access,
    which costs more than the crossing test itself.

    Attributes:
        vertices: ``(T, 3, 3)`` each triangle's vertices [m].
        normals: ``(T, 3)`` each triangle's outward unit normal [-].
        centre: The centre of a sphere that holds the mesh (its box's) [m].
        radius: That sphere's radius [m].
    """

    vertices: FloatArray
    normals: FloatArray
    centre: FloatArray
    radius: float

    @staticmethod
    def of(mesh: trimesh.Trimesh) -> MeshTriangles:
        """The triangles of ``mesh``."""
        vertices = np.ascontiguousarray(mesh.triangles, dtype=float)
        corners = vertices.reshape(-1, 3)
        centre = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
        radius = float(np.sqrt(((corners - centre) ** 2).sum(axis=1).max()))
        return MeshTriangles(
            vertices, np.ascontiguousarray(mesh.face_normals, dtype=float), centre, radius
        )


def mesh_crossings(
    mesh: MeshTriangles, origin: FloatArray, direction: FloatArray
) -> tuple[FloatArray, NDArray[np.int_], FloatArray, FloatArray]:
    """Where a ray crosses a mesh: points, triangles, outward normals, distances along it.

    Every crossing ahead of ``origin`` (`ray_triangle_crossings`), in no particular order.

    Args:
        mesh: The mesh's triangles.
        origin: The ray's origin [m].
        direction: Its unit direction [-].

    Returns:
        The crossings' points [m], triangles, outward normals [-] and distances along the ray
        [m], one row each.
    """
    count = mesh.vertices.shape[0]
    distances = np.empty(count)
    triangles = np.empty(count, dtype=np.int64)
    origin = np.ascontiguousarray(origin, dtype=float)
    direction = np.ascontiguousarray(direction, dtype=float)
    found = ray_triangle_crossings(mesh.vertices, origin, direction, distances, triangles)
    distances, triangles = distances[:found], triangles[:found]
    points = origin + distances[:, None] * direction
    return points, triangles, mesh.normals[triangles], distances


def pick_crossing(
    normals: FloatArray, distances: FloatArray, direction: FloatArray, kind: ContactKind
) -> int | None:
    """The crossing a contact of ``kind`` acts at (None: no crossing on that side).

    A push acts where its line first enters the surface (the nearest crossing whose normal
    faces the force), a pull where it last leaves it; of crossings at the same distance (a line
    through an edge) the first listed for a push, the last for a pull.
    """
    facing = normals @ direction
    side = np.flatnonzero(facing < 0.0 if kind == "push" else facing > 0.0)
    if not side.size:
        return None
    along = distances[side]
    if kind == "push":
        return int(side[np.argmin(along)])
    return int(side[side.size - 1 - np.argmax(along[::-1])])


def body_crossings(
    meshes: LinkMeshes, data: pin.Data, joints: list[int], start: FloatArray, direction: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.int_]]:
    """Where a ray crosses the meshes of ``joints``' bodies, placed as ``data`` holds them.

    Each mesh is crossed in its joint's frame, where its triangles are kept.

    Args:
        meshes: The robot's link meshes.
        data: The model's data, its joints placed (``oMi``).
        joints: The bodies' joints (Pinocchio indices; those without a mesh are passed over).
        start: The ray's origin, world [m].
        direction: Its unit direction, world [-].

    Returns:
        The crossings' points and outward normals (world axes) [m, -], their distances along
        the ray [m] and the joint whose body each is on.
    """
    points: list[FloatArray] = []
    normals: list[FloatArray] = []
    distances: list[FloatArray] = []
    owners: list[NDArray[np.int_]] = []
    for carrier in joints:
        mesh = meshes.joint_triangles(carrier)
        if mesh is None:
            continue
        placement = data.oMi[carrier]
        rotation = placement.rotation
        hits, _, faces, along = mesh_crossings(
            mesh, placement.actInv(start), rotation.T @ direction
        )
        if not along.size:
            continue
        points.append(hits @ rotation.T + placement.translation)
        normals.append(faces @ rotation.T)
        distances.append(along)
        owners.append(np.full(along.size, carrier))
    if not points:
        empty = np.zeros((0, 3))
        return empty, empty, np.zeros(0), np.zeros(0, dtype=int)
    if len(points) == 1:
        return points[0], normals[0], distances[0], owners[0]
    return (
        np.concatenate(points),
        np.concatenate(normals),
        np.concatenate(distances),
        np.concatenate(owners),
    )


CLEARANCE_M = 1e-3
"""How far from its origin a ray's crossing must be to block it [m]: the origin's own surface
is nearer."""


def ray_is_blocked(
    meshes: LinkMeshes,
    data: pin.Data,
    joints: list[int],
    start: FloatArray,
    direction: FloatArray,
    clearance_m: float = CLEARANCE_M,
) -> bool:
    """Whether a ray from ``start`` crosses the mesh of any of ``joints``' bodies.

    Crossings nearer than ``clearance_m`` [m] do not count (the surface the ray starts on).
    Only the meshes whose bounding spheres the ray passes through are crossed. The other
    arguments are `body_crossings`'.
    """
    for joint in joints:
        mesh = meshes.joint_triangles(joint)
        if mesh is None:
            continue
        placement = data.oMi[joint]
        offset = placement.act(mesh.centre) - start
        along = float(offset @ direction)
        if along < -mesh.radius or float(offset @ offset) - along * along > mesh.radius**2:
            continue
        rotation = placement.rotation
        _, _, _, distances = mesh_crossings(mesh, placement.actInv(start), rotation.T @ direction)
        if np.any(distances > clearance_m):
            return True
    return False


def locate_contact_point(
    meshes: LinkMeshes,
    data: pin.Data,
    q: FloatArray,
    line: LineOfAction,
    kind: ContactKind = "push",
    subtree: bool = True,
    kinematics: bool = True,
) -> ContactPoint | None:
    """The contact point of a line of action on its link's surface (or its subtree's).

    Args:
        meshes: The robot's link meshes.
        data: The model's data (work space).
        q: The configuration (the base state's estimate).
        line: The line of action (world axes).
        kind: ``push`` (the force enters the surface there) or ``pull`` (it leaves it).
        subtree: Try the subtree's meshes where the line misses the link's own.
        kinematics: Place the bodies at ``q`` first; False where ``data`` holds them at ``q``
            already (`compute_lines_of_action` on the same data and configuration).

    Returns:
        The point, or None when the line misses the link (and its subtree).
    """
    robot = meshes.robot
    model = robot.pinocchio
    if kinematics:
        pin.forwardKinematics(model, data, q)
    joint = robot.parent_joint(robot.frame_id(line.link))
    start = line.point_m - RAY_REACH_M * line.direction
    # The link's own mesh first, then those of its subtree.
    for on_subtree in (False, True):
        if on_subtree and not subtree:
            break
        joints = [int(j) for j in model.subtrees[joint]][1:] if on_subtree else [joint]
        points, normals, distances, owners = body_crossings(
            meshes, data, joints, start, line.direction
        )
        if not distances.size:
            continue
        k = pick_crossing(normals, distances, line.direction, kind)
        if k is not None:
            link = line.link if not on_subtree else meshes.link_of(int(owners[k]))
            return ContactPoint(link, points[k].copy(), normals[k].copy(), on_subtree)
    return None


NEAREST_WITHIN_M = 0.05
"""How far from the line of action a surface may be for `nearest_contact_point` to take it [m]."""


def nearest_contact_point(
    meshes: LinkMeshes,
    data: pin.Data,
    q: FloatArray,
    line: LineOfAction,
    kind: ContactKind = "push",
    within_m: float = NEAREST_WITHIN_M,
) -> ContactPoint | None:
    """The point of the line's link nearest the line, where the line misses the link.

    A weak force's direction is a few degrees off (1 N of noise on the base's force against an
    8 N push), and its line, half a metre from the base, then passes a forearm by a centimetre
    or two without crossing it. The link is still known; the contact is taken at the centre of
    the link's triangle nearest the line among those that face the right way (against the
    force for a push, along it for a pull).

    Args:
        meshes: The robot's link meshes.
        data: The model's data (work space).
        q: The configuration (the base state's estimate).
        line: The line of action (world axes).
        kind: ``push`` or ``pull``.
        within_m: Farthest the triangle may be from the line [m].

    Returns:
        The point (``on_subtree`` False), or None where the link has no mesh or none of its
        triangles is that near.
    """
    robot = meshes.robot
    model = robot.pinocchio
    pin.forwardKinematics(model, data, q)
    joint = int(model.frames[robot.frame_id(line.link)].parentJoint)
    triangles = meshes.joint_triangles(joint)
    if triangles is None:
        return None
    placement = data.oMi[joint]
    direction = placement.rotation.T @ line.direction
    through = placement.actInv(np.asarray(line.point_m, dtype=float))
    centres = triangles.vertices.mean(axis=1)
    offsets = centres - through
    distances = np.linalg.norm(offsets - np.outer(offsets @ direction, direction), axis=1)
    facing = triangles.normals @ direction
    distances[facing >= 0.0 if kind == "push" else facing <= 0.0] = np.inf
    k = int(np.argmin(distances))
    if not distances[k] <= within_m:
        return None
    return ContactPoint(
        line.link,
        np.asarray(placement.act(centres[k])),
        np.asarray(placement.rotation @ triangles.normals[k]),
        False,
    )
