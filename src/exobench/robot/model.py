"""`RobotModel`: the immutable robot model that controllers and estimators use.

Like Pinocchio, model and data are kept apart: a `RobotModel` never changes after it is built
(adding point masses gives a new model), and the algorithms in `exobench.robot.dynamics` take a
`pinocchio.Data` made by `RobotModel.create_data`.

Configuration vectors follow Pinocchio's conventions: with a free-flyer base,
``q = [p_base (3), quat_base xyzw (4), joints]`` and ``v = [v_base (3, local), ω_base (3, local),
joint velocities]``; with a fixed base, ``q`` and ``v`` hold the joints only.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import (
    RobotModelError,
    UnknownFrameError,
    UnknownJointError,
    format_choices,
)
from exobench.robot.description import RobotDescription
from exobench.robot.jvrc1 import jvrc1_description
from exobench.robot.mesh_file import read_mesh_file
from exobench.robot.point_mass import PointMass
from exobench.robot.urdf import LinkMesh, parse_urdf, read_link_meshes

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Sole:
    """A foot's flat contact rectangle.

    Attributes:
        side: ``"right"`` or ``"left"``.
        link: The foot link.
        frame: Name of the Pinocchio frame at the sole centre (``right_sole``, ``left_sole``).
        center_m: Centre of the sole's bottom face in the link frame [m].
        half_extents_m: Half length (x) and half width (y) [m].
    """

    side: str
    link: str
    frame: str
    center_m: tuple[float, float, float]
    half_extents_m: tuple[float, float]


@dataclass(frozen=True, eq=False)
class RobotModel:
    """The robot as the controller knows it.

    Build it with `load_robot_model`; treat ``pinocchio`` as read-only.

    Attributes:
        description: What the URDF does not say (groups, named frames, soles).
        pinocchio: The Pinocchio model (free-flyer or fixed base), point masses included.
        fixed_base: Whether the base is fixed to the world (robot on a stand).
        meshes: The URDF's meshes, resolved to files.
        soles: The soles by side.
        point_masses: The point masses added to the URDF's links.
        joint_names: The actuated joints, in the order of every joint vector exobench uses.
    """

    description: RobotDescription
    pinocchio: pin.Model
    fixed_base: bool
    meshes: tuple[LinkMesh, ...]
    soles: dict[str, Sole]
    point_masses: tuple[PointMass, ...] = ()
    joint_names: tuple[str, ...] = field(default=())
    # `frame_id`'s answers: the estimators ask for a dozen frames on every reading.
    _frame_ids: dict[str, int] = field(default_factory=dict, init=False, repr=False, compare=False)
    _carrying: FloatArray | None = field(default=None, init=False, repr=False, compare=False)
    _parent_joints: tuple[int, ...] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    @property
    def urdf_path(self) -> Path:
        """The URDF file the model was loaded from."""
        return self.description.urdf

    @property
    def nq(self) -> int:
        """Size of the configuration vector."""
        return int(self.pinocchio.nq)

    @property
    def nv(self) -> int:
        """Size of the velocity vector."""
        return int(self.pinocchio.nv)

    @property
    def base_dofs(self) -> int:
        """Number of base velocity coordinates: 6 with a free-flyer, 0 with a fixed base."""
        return 0 if self.fixed_base else 6

    @property
    def n_joints(self) -> int:
        """Number of actuated joints."""
        return len(self.joint_names)

    @property
    def total_mass_kg(self) -> float:
        """Total mass, point masses included [kg]."""
        return float(pin.computeTotalMass(self.pinocchio))

    def inertial_parameters(self) -> list[float]:
        """Every body's mass [kg], centre of mass [m] and inertia [kg·m²], as one flat list.

        What a cache of results computed from this model must key on besides the URDF: the
        same URDF with other inertial parameters (`robot.model_error`'s believed model, point
        masses) is another model.
        """
        values: list[float] = []
        for inertia in self.pinocchio.inertias:
            values.append(float(inertia.mass))
            values.extend(float(v) for v in inertia.lever)
            values.extend(float(v) for v in np.asarray(inertia.inertia)[np.triu_indices(3)])
        return values

    def create_data(self) -> pin.Data:
        """A fresh Pinocchio data buffer for this model."""
        return self.pinocchio.createData()

    def joint_index(self, name: str) -> int:
        """Index of a joint in the joint vectors (``q[base:]``, ``τ``, commands).

        Raises:
            UnknownJointError: If the joint does not exist.
        """
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise UnknownJointError(
                f"unknown joint '{name}' for {self.description.name}",
                hint=f"valid joints: {format_choices(self.joint_names)}",
            ) from None

    def joint_indices(self, names: tuple[str, ...] | list[str]) -> list[int]:
        """Indices of several joints in the joint vectors."""
        return [self.joint_index(n) for n in names]

    def group(self, name: str) -> tuple[str, ...]:
        """The joints of a named group.

        Raises:
            UnknownJointError: If the group does not exist.
        """
        groups = self.description.joint_groups
        if name not in groups:
            raise UnknownJointError(
                f"unknown joint group '{name}'",
                hint=f"valid groups: {format_choices(sorted(groups))}",
            )
        return groups[name]

    def frame_name(self, role: str) -> str:
        """The URDF frame that plays a named role (``right_ft_sensor``, ``right_wrist``, ...).

        Raises:
            UnknownFrameError: If the role is not described.
        """
        frames = self.description.frames
        if role not in frames:
            raise UnknownFrameError(
                f"no frame with role '{role}' in the {self.description.name} description",
                hint=f"valid roles: {format_choices(sorted(frames))}",
            )
        return frames[role]

    def frame_id(self, name: str) -> int:
        """Pinocchio id of a frame or link, by its name or by its role.

        Raises:
            UnknownFrameError: If no such frame exists.
        """
        known = self._frame_ids.get(name)
        if known is not None:
            return known
        asked, name = name, self.description.frames.get(name, name)
        if not self.pinocchio.existFrame(name):
            names = [f.name for f in self.pinocchio.frames]
            raise UnknownFrameError(
                f"unknown frame '{name}' for {self.description.name}",
                hint=f"valid frames: {format_choices(names)}",
            )
        self._frame_ids[asked] = int(self.pinocchio.getFrameId(name))
        return self._frame_ids[asked]

    def carrying_columns(self) -> FloatArray:
        """(njoints x nv) which velocity coordinates move each Pinocchio joint's body.

        Row ``j`` holds 1 for the coordinates of the joints from the base to ``j`` (its
        supports), 0 for the others: the body's Jacobian in world axes is the model's
        (``data.J``) times row ``j``, column-wise. Made once; the estimators use it every
        reading.
        """
        if self._carrying is None:
            model = self.pinocchio
            table = np.zeros((model.njoints, model.nv))
            for joint in range(model.njoints):
                for j in model.supports[joint]:
                    if j > 0:
                        v = model.joints[j].idx_v
                        table[joint, v : v + model.joints[j].nv] = 1.0
            table.setflags(write=False)
            object.__setattr__(self, "_carrying", table)
        assert self._carrying is not None
        return self._carrying

    def parent_joint(self, frame: int) -> int:
        """The Pinocchio joint that carries frame ``frame`` (by its id)."""
        if self._parent_joints is None:
            joints = tuple(int(f.parentJoint) for f in self.pinocchio.frames)
            object.__setattr__(self, "_parent_joints", joints)
        assert self._parent_joints is not None
        return self._parent_joints[frame]

    def joint_position_limits(self) -> tuple[FloatArray, FloatArray]:
        """Lower and upper joint position limits [rad], in joint order."""
        lower = self.pinocchio.lowerPositionLimit[self.nq - self.n_joints :]
        upper = self.pinocchio.upperPositionLimit[self.nq - self.n_joints :]
        return np.array(lower, dtype=float), np.array(upper, dtype=float)

    def joint_effort_limits(self) -> FloatArray:
        """Joint effort limits [N·m], in joint order."""
        return np.array(self.pinocchio.effortLimit[self.base_dofs :], dtype=float)

    def configuration(
        self,
        joint_positions: FloatArray,
        base_position: FloatArray | None = None,
        base_quaternion_xyzw: FloatArray | None = None,
    ) -> FloatArray:
        """Assemble a configuration vector from joint angles and a base pose.

        Args:
            joint_positions: Joint angles in `joint_names` order [rad].
            base_position: Base position in the world [m] (free-flyer only; default origin).
            base_quaternion_xyzw: Base orientation (free-flyer only; default identity).

        Returns:
            The configuration vector ``q``.
        """
        joint_positions = np.asarray(joint_positions, dtype=float)
        if joint_positions.shape != (self.n_joints,):
            raise RobotModelError(
                f"expected {self.n_joints} joint positions, got shape {joint_positions.shape}"
            )
        if self.fixed_base:
            return joint_positions.copy()
        position = np.zeros(3) if base_position is None else np.asarray(base_position, float)
        quat = np.array([0, 0, 0, 1.0]) if base_quaternion_xyzw is None else base_quaternion_xyzw
        return np.concatenate([position, np.asarray(quat, float), joint_positions])

    def joint_positions(self, q: FloatArray) -> FloatArray:
        """The joint part of a configuration vector [rad]."""
        return np.asarray(q[self.nq - self.n_joints :], dtype=float)

    def with_point_masses(self, masses: tuple[PointMass, ...] | list[PointMass]) -> RobotModel:
        """A new model with point masses added (the original is unchanged).

        Args:
            masses: The point masses; their frames must exist and their names be new.

        Returns:
            The new model.
        """
        model = pin.Model(self.pinocchio)
        known = {p.name for p in self.point_masses}
        for mass in masses:
            if mass.name in known or model.existFrame(mass.name):
                raise RobotModelError(f"a frame or point mass named '{mass.name}' exists already")
            known.add(mass.name)
            parent = model.frames[self.frame_id(mass.frame)]
            placement = parent.placement * pin.SE3(np.eye(3), np.asarray(mass.offset_m, float))
            inertia = pin.Inertia(mass.mass_kg, np.zeros(3), np.eye(3) * mass.sphere_inertia_kgm2)
            model.appendBodyToJoint(parent.parentJoint, inertia, placement)
            model.addBodyFrame(mass.name, parent.parentJoint, placement, self.frame_id(mass.frame))
        return RobotModel(
            description=self.description,
            pinocchio=model,
            fixed_base=self.fixed_base,
            meshes=self.meshes,
            soles=self.soles,
            point_masses=(*self.point_masses, *masses),
            joint_names=self.joint_names,
        )


def fit_sole(mesh: LinkMesh) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """Fit a sole rectangle to the bottom of a foot mesh's bounding box in the link frame.

    Args:
        mesh: The foot link's mesh.

    Returns:
        The centre of the bottom face [m] and the half length and width [m].
    """
    loaded = read_mesh_file(mesh.path)
    vertices = np.asarray(loaded.vertices) * np.asarray(mesh.scale)
    vertices = vertices @ mesh.origin[:3, :3].T + mesh.origin[:3, 3]
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    center = ((low[0] + high[0]) / 2, (low[1] + high[1]) / 2, low[2])
    half = ((high[0] - low[0]) / 2, (high[1] - low[1]) / 2)
    return (float(center[0]), float(center[1]), float(center[2])), (float(half[0]), float(half[1]))


def check_physical_parameters(model: pin.Model, urdf_path: Path, first_joint: int) -> None:
    """Refuse a URDF whose masses, inertias or joint limits cannot be a robot's.

    Pinocchio loads a negative or NaN mass, or a lower limit above the upper, without a word, and
    the robot then weighs nothing or every posture is out of range.

    Raises:
        RobotModelError: Naming the link or joint and what is wrong.
    """
    for i in range(1, model.njoints):
        inertia = model.inertias[i]
        body = model.names[i]
        if not np.isfinite(inertia.mass) or inertia.mass < 0.0:
            raise RobotModelError(
                f"{urdf_path}: the links on joint '{body}' have mass {inertia.mass}",
                hint="every link's <mass value> must be a finite number ≥ 0 [kg]",
            )
        rotational = np.asarray(inertia.inertia)
        if not np.all(np.isfinite(rotational)) or np.linalg.eigvalsh(rotational).min() < -1e-9:
            raise RobotModelError(
                f"{urdf_path}: the links on joint '{body}' have an inertia that is not "
                "positive semi-definite or not finite",
                hint="check the links' <inertia> (ixx, iyy, izz ≥ 0, triangle inequalities)",
            )
    if sum(model.inertias[i].mass for i in range(1, model.njoints)) <= 0.0:
        raise RobotModelError(f"{urdf_path}: the robot has no mass", hint="give its links masses")
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for i in range(first_joint, model.njoints):
        q = model.joints[i].idx_q
        v = model.joints[i].idx_v
        name = model.names[i]
        if np.isnan(lower[q]) or np.isnan(upper[q]) or lower[q] > upper[q]:
            raise RobotModelError(
                f"{urdf_path}: joint '{name}' has limits lower {lower[q]} > upper {upper[q]}",
                hint="give <limit lower=... upper=...> with lower ≤ upper",
            )
        effort = model.effortLimit[v]
        if not np.isfinite(effort) or effort < 0.0:
            raise RobotModelError(
                f"{urdf_path}: joint '{name}' has effort limit {effort}",
                hint="give <limit effort=...> as a finite number ≥ 0 [N·m]",
            )


def _check_joints(owner: str, names: Iterable[str], joint_names: tuple[str, ...]) -> None:
    """Raise `UnknownJointError` for the first of ``names`` the URDF lacks (``owner`` names it)."""
    for name in names:
        if name not in joint_names:
            raise UnknownJointError(
                f"{owner} names unknown joint '{name}'",
                hint=f"valid joints: {format_choices(joint_names)}",
            )


def load_robot_model(
    description: RobotDescription | None = None,
    *,
    fixed_base: bool = False,
    point_masses: tuple[PointMass, ...] | list[PointMass] = (),
) -> RobotModel:
    """Load a robot model from a URDF and its meshes.

    Args:
        description: The robot description; the bundled JVRC-1 when omitted.
        fixed_base: Fix the base to the world (robot on a stand) instead of a free-flyer.
        point_masses: Point masses to attach.

    Returns:
        The robot model.

    Raises:
        URDFNotFoundError: If the URDF does not exist.
        MeshNotFoundError: If a mesh it names cannot be found.
        UnknownJointError: If the description names a joint the URDF lacks.
        UnknownFrameError: If the description names a frame the URDF lacks.
    """
    description = description or jvrc1_description()
    urdf_path = Path(description.urdf)
    root = parse_urdf(urdf_path)
    meshes = read_link_meshes(root, urdf_path, dict(description.package_dirs))
    try:
        if fixed_base:
            model = pin.buildModelFromUrdf(str(urdf_path))
        else:
            model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as error:
        raise RobotModelError(f"Pinocchio cannot load {urdf_path}: {error}") from None

    first = 1 if fixed_base else 2
    joint_names = tuple(model.names[i] for i in range(first, model.njoints))
    for i in range(first, model.njoints):
        if model.joints[i].nq != 1 or model.joints[i].nv != 1:
            raise RobotModelError(
                f"joint '{model.names[i]}' has {model.joints[i].nq} position coordinates",
                hint="only revolute and prismatic joints are supported",
            )
    for name, limit in description.effort_limits_Nm.items():
        if not model.existJointName(name) or model.getJointId(name) < first:
            raise UnknownJointError(
                f"effort_limits_Nm names unknown joint '{name}'",
                hint=f"valid joints: {format_choices(joint_names)}",
            )
        model.effortLimit[model.joints[model.getJointId(name)].idx_v] = limit
    check_physical_parameters(model, urdf_path, first)

    for group, names in description.joint_groups.items():
        _check_joints(f"joint group '{group}'", names, joint_names)
    for role, name in description.frames.items():
        if not model.existFrame(name):
            raise UnknownFrameError(
                f"frame role '{role}' names unknown frame '{name}'",
                hint="fix the robot description's frames",
            )

    for marker, placed in description.landmarks.items():
        if not model.existFrame(placed.link):
            raise UnknownFrameError(
                f"landmark '{marker}' names unknown link '{placed.link}'",
                hint="fix the robot description's landmarks",
            )
    for segment, names in description.morph_segments.items():
        _check_joints(f"morphing segment '{segment}'", names, joint_names)

    base_joint = model.frames[2 if not fixed_base else 1].parentJoint
    for role in ("imu_accelerometer", "imu_gyrometer"):
        imu = description.frames.get(role)
        if imu is not None and model.frames[model.getFrameId(imu)].parentJoint != base_joint:
            raise RobotModelError(
                f"{description.name}: the IMU frame '{imu}' ({role}) is not on the base link",
                hint="the estimators read the IMU as the base's: name a frame rigid with it",
            )

    soles: dict[str, Sole] = {}
    for side, sole in description.soles.items():
        if not model.existFrame(sole.link):
            raise UnknownFrameError(f"sole '{side}' names unknown link '{sole.link}'")
        center, half = sole.center_m, sole.half_extents_m
        if center is None or half is None:
            foot = [m for m in meshes if m.link == sole.link and m.role == "collision"]
            foot = foot or [m for m in meshes if m.link == sole.link]
            if not foot:
                raise RobotModelError(
                    f"sole '{side}': link '{sole.link}' has no mesh to fit the sole to",
                    hint="give center_m and half_extents_m in the description",
                )
            fitted_center, fitted_half = fit_sole(foot[0])
            center = center or fitted_center
            half = half or fitted_half
        link_frame = model.frames[model.getFrameId(sole.link)]
        placement = link_frame.placement * pin.SE3(np.eye(3), np.asarray(center, float))
        frame_name = f"{side}_sole"
        model.addFrame(
            pin.Frame(
                frame_name,
                link_frame.parentJoint,
                model.getFrameId(sole.link),
                placement,
                pin.FrameType.OP_FRAME,
            )
        )
        soles[side] = Sole(side, sole.link, frame_name, center, half)

    robot = RobotModel(
        description=description,
        pinocchio=model,
        fixed_base=fixed_base,
        meshes=meshes,
        soles=soles,
        joint_names=joint_names,
    )
    return robot.with_point_masses(point_masses) if point_masses else robot
