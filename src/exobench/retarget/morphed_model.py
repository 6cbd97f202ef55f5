"""`MorphedModel`: the robot's kinematics stretched by the morphing, with the human's markers on it.

The morphing (Ayusawa & Yoshida 2017) maps the human's body onto the robot's: per-segment scale
factors `s` stretch the robot's joint placements (`MorphSegment`), and each marker sits at an
offset `o` on a robot link. The human's markers are fitted on this stretched robot; the joint
angles found are the robot's motion. Scales never change a rotation, so for given joint angles
a marker's position is linear in ``(s, o)`` (`marker_position_terms`), which is what makes the
identification a linear least squares between IK passes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import MarkerMapError, RobotModelError, format_choices
from exobench.retarget.landmarks import RobotLandmark
from exobench.retarget.segments import MorphSegment
from exobench.retarget.support_mask import support_mask

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Morphing:
    """The morphing's parameters.

    Attributes:
        scales: Scale factor of each segment [-].
        offsets_m: Each marker's position in its link's frame [m].
    """

    scales: dict[str, float]
    offsets_m: dict[str, FloatArray]


@dataclass(frozen=True)
class MarkerSite:
    """Where a marker is attached in the model.

    Attributes:
        name: The marker.
        link: The robot link frame named by its landmark.
        joint: The joint that carries the link.
        link_in_joint: The link frame's placement in the joint frame.
        segment: Index of the segment whose scale stretches the link (the segment of a joint
            the link carries; None for an end link such as a foot or the head).
    """

    name: str
    link: str
    joint: int
    link_in_joint: pin.SE3
    segment: int | None

    def offset_in_joint(self, offset_in_link: FloatArray) -> FloatArray:
        """A marker offset given in the link frame, in the joint frame [m]."""
        return np.asarray(self.link_in_joint.act(np.asarray(offset_in_link, dtype=float)))

    def offset_in_link(self, offset_in_joint: FloatArray) -> FloatArray:
        """A marker offset given in the joint frame, in the link frame [m]."""
        return np.asarray(self.link_in_joint.actInv(np.asarray(offset_in_joint, dtype=float)))


def marker_sites(
    model: pin.Model, landmarks: dict[str, RobotLandmark], segments: tuple[MorphSegment, ...]
) -> list[MarkerSite]:
    """The sites of the markers on the robot model.

    Raises:
        MarkerMapError: If a landmark names a link the robot does not have.
    """
    owner = segment_of_joints(model, segments)
    sites = []
    for name, landmark in landmarks.items():
        if not model.existFrame(landmark.link):
            links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
            raise MarkerMapError(
                f"marker '{name}': the robot has no link '{landmark.link}'",
                hint=f"links: {format_choices(links)}",
            )
        frame = model.frames[model.getFrameId(landmark.link)]
        joint = int(frame.parentJoint)
        children = [j for j in range(1, model.njoints) if model.parents[j] == joint]
        segment = next((owner[j] for j in children if j in owner), None)
        sites.append(MarkerSite(name, landmark.link, joint, frame.placement, segment))
    return sites


def nominal_offsets(
    sites: list[MarkerSite],
    landmarks: dict[str, RobotLandmark],
    segments: tuple[MorphSegment, ...],
    scales: dict[str, float],
) -> dict[str, FloatArray]:
    """The landmarks' offsets on links stretched by ``scales`` (each by its link's segment) [m]."""
    offsets = {}
    for site in sites:
        scale = 1.0 if site.segment is None else scales[segments[site.segment].name]
        offsets[site.name] = scale * np.asarray(landmarks[site.name].offset_m, dtype=float)
    return offsets


def segment_of_joints(model: pin.Model, segments: tuple[MorphSegment, ...]) -> dict[int, int]:
    """Joint id → index of the segment that scales its placement.

    Raises:
        RobotModelError: If a segment names a joint the robot does not have.
    """
    owner: dict[int, int] = {}
    for index, segment in enumerate(segments):
        for joint in segment.joints:
            if not model.existJointName(joint):
                raise RobotModelError(
                    f"morphing segment '{segment.name}' names unknown joint '{joint}'"
                )
            owner[int(model.getJointId(joint))] = index
    return owner


class MorphedModel:
    """The robot model stretched by a morphing, its markers as frames.

    Args:
        model: The robot's Pinocchio model (free-flyer base).
        segments: The morphing's segments.
        sites: The markers' sites.
        morphing: The scales and the offsets (link frame) to build with.
    """

    def __init__(
        self,
        model: pin.Model,
        segments: tuple[MorphSegment, ...],
        sites: list[MarkerSite],
        morphing: Morphing,
    ) -> None:
        self.base = model
        self.segments = segments
        self.sites = sites
        self.morphing = morphing
        stretched = pin.Model(model)
        for joint, index in segment_of_joints(model, segments).items():
            placement = model.jointPlacements[joint]
            scale = morphing.scales[segments[index].name]
            stretched.jointPlacements[joint] = pin.SE3(
                placement.rotation, scale * placement.translation
            )
        self.marker_frames: list[int] = []
        for site in sites:
            offset = site.offset_in_joint(morphing.offsets_m[site.name])
            frame = pin.Frame(
                f"marker_{site.name}",
                site.joint,
                pin.SE3(np.eye(3), offset),
                pin.FrameType.OP_FRAME,
            )
            self.marker_frames.append(int(stretched.addFrame(frame, False)))
        self.model = stretched
        self.data = stretched.createData()
        # The markers as offsets from the few joints that carry them, for whole-array kinematics.
        self._joints = sorted({int(site.joint) for site in sites})
        self._joint_of = np.array([self._joints.index(int(site.joint)) for site in sites])
        offsets = [site.offset_in_joint(morphing.offsets_m[site.name]) for site in sites]
        self._offsets = np.array([[*o, 1.0] for o in offsets]).reshape(len(sites), 4, 1)
        # [I  −[p]×] per marker: a spatial velocity at the origin to the marker's velocity.
        self._shift = np.zeros((len(sites), 3, 6))
        self._shift[:, [0, 1, 2], [0, 1, 2]] = 1.0
        # Which velocity columns move each marker: those of the joints that carry its joint.
        self._support = np.array([support_mask(stretched, site.joint) for site in sites]).reshape(
            len(sites), stretched.nv
        )

    def joint_placements(self) -> FloatArray:
        """Every joint's world placement in ``data`` as last computed (joints x 4 x 4)."""
        return np.array([placement.homogeneous for placement in self.data.oMi])

    def _positions_from_joints(self, placements: FloatArray | None = None) -> FloatArray:
        """The markers from the joint placements (markers x 3) [m].

        Args:
            placements: Every joint's placement (joints x 4 x 4); None: read the few joints
                that carry markers from ``data.oMi``.
        """
        if placements is None:
            placed = self.data.oMi  # one binding lookup, not one per joint
            carriers = np.array([placed[j].homogeneous for j in self._joints])
        else:
            carriers = placements[self._joints]
        return np.asarray((carriers[self._joint_of] @ self._offsets)[:, :3, 0])

    def marker_positions(self, q: FloatArray) -> FloatArray:
        """World positions of the markers at ``q`` (markers x 3) [m]."""
        pin.forwardKinematics(self.model, self.data, q)
        return self._positions_from_joints()

    def marker_jacobians(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The markers' positions and their Jacobians at ``q``, all markers at once.

        ``data.J`` after `pinocchio.computeJointJacobians` holds every joint's motion
        subspace as a spatial velocity at the world origin; a point ``p`` on a body moves at
        ``v + ω × p`` (its LOCAL_WORLD_ALIGNED frame Jacobian), with the columns of the joints
        that do not carry the body masked out.

        Returns:
            Positions (markers x 3) [m] and Jacobians (markers x 3 x nv) [m/rad, m/m].
        """
        pin.computeJointJacobians(self.model, self.data, q)
        p = self._positions_from_joints()
        return p, self._jacobians_at(p)

    def marker_jacobians_and_placements(
        self, q: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """`marker_jacobians` and every joint's placement, the placements read once.

        Returns:
            Positions (markers x 3) [m], Jacobians (markers x 3 x nv) [m/rad, m/m] and the
            joints' placements (joints x 4 x 4) [m].
        """
        pin.computeJointJacobians(self.model, self.data, q)
        placements = self.joint_placements()
        p = self._positions_from_joints(placements)
        return p, self._jacobians_at(p), placements

    def _jacobians_at(self, p: FloatArray) -> FloatArray:
        """The markers' Jacobians from ``data.J``, the markers at ``p`` (markers x 3 x nv)."""
        shift = self._shift
        shift[:, 0, 4], shift[:, 0, 5] = p[:, 2], -p[:, 1]
        shift[:, 1, 3], shift[:, 1, 5] = -p[:, 2], p[:, 0]
        shift[:, 2, 3], shift[:, 2, 4] = p[:, 1], -p[:, 0]
        return np.asarray(np.matmul(shift, self.data.J) * self._support[:, None, :])


def chain_joints(model: pin.Model, joint: int) -> list[int]:
    """The joints from ``joint`` up to (not including) the root joint, distal first."""
    chain = []
    while joint > 1:
        chain.append(joint)
        joint = int(model.parents[joint])
    return chain


class MarkerPositionTerms:
    """A marker's position as ``fixed + S s + R o``, linear in the scales and the offsets.

    Evaluated on the unstretched model: the vector from a joint's parent to the joint is
    ``R_parent t_joint``, and a segment's scale multiplies the ``t`` of its joints. Which joints
    lie on each marker's chain, and which segment scales each, is worked out once; a call is
    one forward kinematics and a few array products.

    Args:
        model: The unstretched robot model.
        sites: The markers' sites.
        segments: The morphing's segments.
    """

    def __init__(
        self, model: pin.Model, sites: list[MarkerSite], segments: tuple[MorphSegment, ...]
    ) -> None:
        self.model = model
        self.data = model.createData()
        owner = segment_of_joints(model, segments)
        n_joints = model.njoints
        self.fixed_chain = np.zeros((len(sites), n_joints))
        self.segment_chain = np.zeros((len(segments), len(sites), n_joints))
        for m, site in enumerate(sites):
            for joint in chain_joints(model, site.joint):
                if joint in owner:
                    self.segment_chain[owner[joint], m, joint] = 1.0
                else:
                    self.fixed_chain[m, joint] = 1.0
        self.parents = np.array([max(int(p), 0) for p in model.parents])
        self.translations = np.array(
            [model.jointPlacements[j].translation for j in range(n_joints)]
        )
        self.translations[:2] = 0.0  # the universe and the root joint carry no placement step
        self.site_joints = np.array([site.joint for site in sites])

    def __call__(self, q: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``fixed`` (markers x 3) [m], ``S`` (markers x 3 x segments) [m], ``R`` (m. x 3 x 3)."""
        pin.forwardKinematics(self.model, self.data, q)
        placements = np.array([placement.homogeneous for placement in self.data.oMi])
        return self.from_placements(placements)

    def from_placements(self, placements: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The terms from every joint's world placement (joints x 4 x 4) at the posture.

        A morphing changes no rotation, so the placements of the morphed model at the same
        ``q`` serve as well as the unstretched model's: only their rotations are read, and the
        root's translation (which no scale changes either). Stacked placements
        (frames x joints x 4 x 4) give stacked terms (a leading frame axis on each).
        """
        rotations = placements[..., :3, :3]
        steps = (rotations[..., self.parents, :, :] @ self.translations[:, :, None])[..., 0]
        fixed = placements[..., 1, None, :3, 3] + self.fixed_chain @ steps
        n_segments, n_markers, n_joints = self.segment_chain.shape
        stretch = (self.segment_chain.reshape(-1, n_joints) @ steps).reshape(
            *steps.shape[:-2], n_segments, n_markers, 3
        )
        return fixed, np.moveaxis(stretch, -3, -1), rotations[..., self.site_joints, :, :]


def marker_position_terms(
    model: pin.Model,
    data: pin.Data,
    q: FloatArray,
    sites: list[MarkerSite],
    segment_of: dict[int, int],
    n_segments: int,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """A marker's position at ``q`` as ``fixed + S s + R o``, joint by joint (the reference).

    The slow, plain form of `MarkerPositionTerms`, kept as its check.

    Args:
        model: The unstretched robot model.
        data: Its data.
        q: Joint configuration (Pinocchio's convention).
        sites: The markers' sites.
        segment_of: Joint id → segment index (`segment_of_joints`).
        n_segments: Number of segments.

    Returns:
        ``fixed`` (markers x 3) [m], ``S`` (markers x 3 x segments) [m] and ``R``
        (markers x 3 x 3), the rotation of each marker's joint frame.
    """
    pin.forwardKinematics(model, data, q)
    fixed = np.zeros((len(sites), 3))
    stretch = np.zeros((len(sites), 3, n_segments))
    rotation = np.zeros((len(sites), 3, 3))
    for m, site in enumerate(sites):
        fixed[m] = data.oMi[1].translation
        for joint in chain_joints(model, site.joint):
            step = data.oMi[int(model.parents[joint])].rotation @ (
                model.jointPlacements[joint].translation
            )
            index = segment_of.get(joint)
            if index is None:
                fixed[m] += step
            else:
                stretch[m, :, index] += step
        rotation[m] = data.oMi[site.joint].rotation
    return fixed, stretch, rotation
