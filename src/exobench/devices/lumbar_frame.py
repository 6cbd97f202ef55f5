"""The mechanism of a lumbar exoskeleton as bodies of their own: back frame, hinges, thigh arms.

The back frame is a free body held on the robot's trunk by three straps (two shoulder straps and
a back pad); a thigh arm hangs from each hinge beside the hip and holds a cuff on the front of
the thigh. Straps and cuffs are spring-dampers between a point of the device and a point of the
robot, never rigid welds; a cuff is much softer along the thigh than across it, as a pad that
slides, so that the hinge need not be coaxial with the robot's hip and waist joints. Both
sides of each strap force act at the robot's anchor point, so action and reaction balance.

Hinge angle ``φ`` is flexion-positive: 0 with the thigh parallel to the trunk, positive when the
trunk bends forward relative to the thigh. A device drives the hinges with a generalized torque
on ``φ`` (negative = extension, lifting the trunk).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

from exobench.devices.config import LumbarFrameConfig, LumbarFrameGeometry
from exobench.devices.generalized_force import pinocchio_generalized_into
from exobench.devices.strap_law import dof_chains, lumbar_frame_forces
from exobench.robot.fit_lumbar_device import lumbar_device_fit
from exobench.robot.lumbar_device_fit import LumbarDeviceFit
from exobench.robot.model import RobotModel

if TYPE_CHECKING:
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
SIDES = ("right", "left")
HINGE_AXIS = np.array([0.0, -1.0, 0.0])  # in the frame: positive rotation = flexion
FRAME_RGBA = [0.18, 0.42, 0.78, 1.0]
PAD_RGBA = [0.9, 0.9, 0.92, 1.0]


def fitted_geometry(robot: RobotModel, given: LumbarFrameGeometry) -> LumbarDeviceFit:
    """The device's placement: each point ``given`` names, the robot's fit for the others."""
    fit = lumbar_device_fit(robot)
    chosen = {k: v for k, v in given.model_dump().items() if v is not None}
    return fit.model_copy(update=chosen)


def _mirror(point: tuple[float, float, float], side: str) -> FloatArray:
    x, y, z = point
    return np.array([x, -y if side == "right" else y, z])


def rotate_flexion(vector: FloatArray, angle_rad: float) -> FloatArray:
    """Rotate a frame-coordinates vector by hinge angle ``φ`` about the hinge axis (−y)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    x, y, z = vector
    # Rotation about -y by φ equals rotation about +y by -φ.
    return np.array([c * x - s * z, y, s * x + c * z])


class LumbarFrameMechanism:
    """Back frame, hinges and thigh arms; their straps; the bookkeeping of their forces.

    Args:
        robot: The robot that wears it (needs frame roles ``trunk``, ``right_thigh``,
            ``left_thigh``).
        config: Mass, straps and geometry.
    """

    def __init__(self, robot: RobotModel, config: LumbarFrameConfig) -> None:
        self.robot = robot
        self.config = config
        self.trunk_link = robot.frame_name("trunk")
        self.thigh_links = {side: robot.frame_name(f"{side}_thigh") for side in SIDES}
        g = fitted_geometry(robot, config.geometry)
        self.hinges = {side: _mirror(g.hinge_in_trunk_m, side) for side in SIDES}
        self.trunk_anchors = {
            "shoulder_right": _mirror(g.shoulder_anchor_in_trunk_m, "right"),
            "shoulder_left": _mirror(g.shoulder_anchor_in_trunk_m, "left"),
            "back_pad": np.asarray(g.back_pad_anchor_in_trunk_m, dtype=float),
        }
        self.cuff_in_thigh = np.asarray(g.cuff_anchor_in_thigh_m, dtype=float)
        self.frame_center = np.asarray(g.frame_center_in_trunk_m, dtype=float)
        # The cuffs in trunk coordinates with every joint at zero: the design posture.
        data = robot.create_data()
        q = robot.configuration(np.zeros(robot.n_joints))
        pin.framesForwardKinematics(robot.pinocchio, data, q)
        trunk = data.oMf[robot.frame_id(self.trunk_link)]
        self.cuffs_in_trunk = {
            side: trunk.actInv(data.oMf[robot.frame_id(link)].act(self.cuff_in_thigh))
            for side, link in self.thigh_links.items()
        }
        self.arm_mass_kg = config.mass_kg * config.arm_mass_fraction
        self.frame_mass_kg = config.mass_kg - 2 * self.arm_mass_kg
        self._robot_qfrc = np.zeros(0)
        self._actuator_qfrc = np.zeros(0)
        self.attachment_names = (*self.trunk_anchors, *(f"cuff_{s}" for s in SIDES))
        self.attachment_forces = np.zeros((len(self.attachment_names), 3))
        self.attachment_points = np.zeros((len(self.attachment_names), 3))

    @property
    def attachment_anchors(self) -> tuple[tuple[str, str, FloatArray], ...]:
        """Where the device touches the robot, in `attachment_names` order.

        Each attachment's name, the robot link it holds and its point in that link [m].
        """
        trunk = tuple((n, self.trunk_link, p) for n, p in self.trunk_anchors.items())
        cuffs = tuple(
            (f"cuff_{s}", link, self.cuff_in_thigh) for s, link in self.thigh_links.items()
        )
        return trunk + cuffs

    # ----------------------------------------------------------------- building the scene
    def add_to_spec(self, spec: mujoco.MjSpec) -> None:
        """Add frame, arms, sites and anchor sites on the robot's links."""
        trunk = spec.body(self.trunk_link)
        for name, point in self.trunk_anchors.items():
            trunk.add_site(name=f"device_anchor_{name}", pos=list(point), size=[0.008, 0, 0])
        for side, link in self.thigh_links.items():
            spec.body(link).add_site(
                name=f"device_anchor_cuff_{side}", pos=list(self.cuff_in_thigh), size=[0.008, 0, 0]
            )

        frame = spec.worldbody.add_body(name="device_frame")
        frame.add_freejoint(name="device_frame_free")
        frame.explicitinertial = True
        frame.mass = self.frame_mass_kg
        frame.ipos = list(self.frame_center)
        frame.iquat = [1.0, 0.0, 0.0, 0.0]
        size = np.array([0.06, 0.34, 0.45])  # a backpack-sized box
        frame.inertia = [
            self.frame_mass_kg / 12.0 * (size[1] ** 2 + size[2] ** 2),
            self.frame_mass_kg / 12.0 * (size[0] ** 2 + size[2] ** 2),
            self.frame_mass_kg / 12.0 * (size[0] ** 2 + size[1] ** 2),
        ]
        visual = {"contype": 0, "conaffinity": 0, "group": 1, "mass": 0.0}
        center = self.frame_center
        frame.add_geom(
            name="device_backpack",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[center[0], 0.0, center[2] + 0.04],
            size=[0.03, 0.12, 0.17],
            rgba=FRAME_RGBA,
            **visual,
        )
        for name, point in self.trunk_anchors.items():
            frame.add_site(name=f"device_frame_{name}", pos=list(point), size=[0.008, 0, 0])
            frame.add_geom(
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[center[0] + 0.01, point[1] * 0.8, point[2], *point],
                size=[0.012, 0, 0],
                rgba=PAD_RGBA,
                **visual,
            )
        for side in SIDES:
            hinge = self.hinges[side]
            top = np.array([center[0] + 0.02, hinge[1] * 0.85, center[2] - 0.08])
            frame.add_geom(
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[*top, *hinge],
                size=[0.015, 0, 0],
                rgba=FRAME_RGBA,
                **visual,
            )
            frame.add_geom(
                type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                pos=list(hinge),
                quat=[np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0],
                size=[0.04, 0.02, 0],
                rgba=[0.25, 0.25, 0.3, 1.0],
                **visual,
            )
            arm = frame.add_body(name=f"device_arm_{side}", pos=list(hinge))
            arm.add_joint(
                name=f"device_hinge_{side}",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=list(HINGE_AXIS),
                damping=[self.config.hinge_damping_Nms_per_rad, 0.0, 0.0],
            )
            cuff = self.cuffs_in_trunk[side] - hinge
            arm.explicitinertial = True
            arm.mass = self.arm_mass_kg
            arm.ipos = list(cuff / 2.0)
            arm.iquat = [1.0, 0.0, 0.0, 0.0]
            length = float(np.linalg.norm(cuff))
            arm.inertia = [self.arm_mass_kg * length**2 / 12.0] * 2 + [1e-4]
            side_point = np.array([cuff[0] * 0.3, 0.0, cuff[2]])
            for a, b in ((np.zeros(3), side_point), (side_point, cuff)):
                arm.add_geom(
                    type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                    fromto=[*a, *b],
                    size=[0.012, 0, 0],
                    rgba=FRAME_RGBA,
                    **visual,
                )
            arm.add_geom(
                name=f"device_cuff_pad_{side}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=list(cuff),
                size=[0.01, 0.05, 0.05],
                rgba=PAD_RGBA,
                **visual,
            )
            arm.add_site(name=f"device_cuff_{side}", pos=list(cuff), size=[0.008, 0, 0])

    def bind(self, scene: Scene) -> None:
        """Resolve ids in the compiled scene."""
        model = scene.model
        self.scene = scene
        self.frame_body = model.body("device_frame").id
        self.trunk_body = model.body(self.trunk_link).id
        self.thigh_bodies = {s: model.body(link).id for s, link in self.thigh_links.items()}
        self.arm_bodies = {s: model.body(f"device_arm_{s}").id for s in SIDES}
        free = model.joint("device_frame_free")
        self.frame_qpos = int(free.qposadr[0])
        self.frame_dof = int(free.dofadr[0])
        self.hinge_qpos = {s: int(model.joint(f"device_hinge_{s}").qposadr[0]) for s in SIDES}
        self.hinge_dof = {s: int(model.joint(f"device_hinge_{s}").dofadr[0]) for s in SIDES}
        site = model.site
        names = [(f"device_anchor_{n}", f"device_frame_{n}") for n in self.trunk_anchors]
        names += [(f"device_anchor_cuff_{s}", f"device_cuff_{s}") for s in SIDES]
        self._robot_sites = np.array([site(r).id for r, _ in names])
        self._device_sites = np.array([site(d).id for _, d in names])
        self._robot_bodies = np.array([model.site_bodyid[i] for i in self._robot_sites])
        self._device_bodies = np.array([model.site_bodyid[i] for i in self._device_sites])
        configs = [self.config.trunk_attachment] * len(self.trunk_anchors)
        configs += [self.config.thigh_attachment] * len(SIDES)
        self._gains = [
            (
                cfg.stiffness_N_per_m,
                cfg.damping_Ns_per_m,
                0.0
                if cfg.axial_stiffness_N_per_m is None
                else cfg.axial_stiffness_N_per_m - cfg.stiffness_N_per_m,
                0.0
                if cfg.axial_damping_Ns_per_m is None
                else cfg.axial_damping_Ns_per_m - cfg.damping_Ns_per_m,
            )
            for cfg in configs
        ]
        self._all_sites = np.concatenate([self._robot_sites, self._device_sites])
        self._all_bodies = np.concatenate([self._robot_bodies, self._device_bodies])
        self._all_roots = model.body_rootid[self._all_bodies]
        n_trunk = len(self.trunk_anchors)
        self._groups = [(self.trunk_body, self.frame_body, list(range(n_trunk)))]
        for i, s in enumerate(SIDES):
            self._groups.append((self.thigh_bodies[s], self.arm_bodies[s], [n_trunk + i]))
        self._cuff_sites = {s: int(self._device_sites[n_trunk + i]) for i, s in enumerate(SIDES)}
        self._cuff_site_ids = np.array([self._cuff_sites[s] for s in SIDES])
        self._hinge_dofs = np.array([self.hinge_dof[s] for s in SIDES])
        self._group_bodies = np.array([(robot, device) for robot, device, _ in self._groups])
        self._group_rows = np.array([(rows[0], rows[-1] + 1) for _, _, rows in self._groups])
        self._drive_bodies = np.array(
            [
                self.frame_body,
                self.trunk_body,
                *(self.arm_bodies[s] for s in SIDES),
                *(self.thigh_bodies[s] for s in SIDES),
            ]
        )
        self._chains = dof_chains(model)
        self._body_rootid = np.asarray(model.body_rootid, dtype=np.int64)
        self._gain_table = np.array(self._gains, dtype=float)
        self._wrenches = np.zeros((len(self._groups), 3, 3))
        self._drive_forces = np.zeros((len(SIDES), 3))
        self._robot_qfrc = np.zeros(model.nv)
        self._actuator_qfrc = np.zeros(model.nv)
        self._robot_tau = np.zeros(self.robot.nv)
        self._actuator_tau = np.zeros(self.robot.nv)

    # ----------------------------------------------------------------- state
    def reset(self, data: mujoco.MjData) -> None:
        """Put the frame on the trunk and close each arm onto its thigh (robot kinematics done).

        The frame takes the trunk's pose; each hinge angle is the one that brings the cuff onto
        the line of its thigh (the cuff may sit anywhere along it, as a pad slides).
        """
        model = self.scene.model
        data.qpos[self.frame_qpos : self.frame_qpos + 3] = data.xpos[self.trunk_body]
        data.qpos[self.frame_qpos + 3 : self.frame_qpos + 7] = data.xquat[self.trunk_body]
        data.qvel[self.frame_dof : self.frame_dof + 6] = 0.0
        origin = data.xpos[self.trunk_body]
        rotation = data.xmat[self.trunk_body].reshape(3, 3)
        for side in SIDES:
            hinge = self.hinges[side]
            cuff = self.cuffs_in_trunk[side] - hinge
            thigh = self.thigh_bodies[side]
            anchor = data.xpos[thigh] + data.xmat[thigh].reshape(3, 3) @ self.cuff_in_thigh
            axis = data.xmat[thigh].reshape(3, 3)[:, 2]

            def off_line(
                angle: float,
                hinge: FloatArray = hinge,
                cuff: FloatArray = cuff,
                anchor: FloatArray = anchor,
                axis: FloatArray = axis,
            ) -> float:
                point = origin + rotation @ (hinge + rotate_flexion(cuff, angle))
                gap = point - anchor
                return float(np.linalg.norm(gap - (gap @ axis) * axis))

            best = minimize_scalar(off_line, bounds=(-1.0, 2.8), method="bounded")
            data.qpos[self.hinge_qpos[side]] = best.x
            data.qvel[self.hinge_dof[side]] = 0.0
        mujoco.mj_kinematics(model, data)

    def set_attachment_share(self, name: str, share: float) -> None:
        """Scale one strap's stiffness and damping to ``share`` of its own (a slipping strap).

        Raises:
            KeyError: If no attachment has that name (`attachment_names`).
        """
        i = self.attachment_names.index(name)
        k, c, dk, dc = self._gains[i]
        self._gain_table[i] = (share * k, share * c, share * dk, share * dc)

    def restore_attachments(self) -> None:
        """Every strap at its own stiffness and damping again."""
        self._gain_table = np.array(self._gains, dtype=float)

    @property
    def gain_table(self) -> FloatArray:
        """Each strap's ``(k, c, k_ax, c_ax)`` now (a slipping strap's scaled), a view."""
        return self._gain_table

    def kernel_ids(self) -> tuple[IntArray, ...]:
        """The ids `pneumatic_lumbar_step` takes, in its order (after `bind`).

        ``(chains, body_rootid, sites, bodies, roots, group_rows, group_bodies, drive_bodies,
        cuff_sites, hinge_dofs, hinge_qpos, dof_index)``: `lumbar_frame_forces`'s, each hinge's
        ``qpos`` address (right, left) and the robot joints' ``qvel`` addresses.
        """
        ids = (
            self._chains,
            self._body_rootid,
            self._all_sites,
            self._all_bodies,
            self._all_roots,
            self._group_rows,
            self._group_bodies,
            self._drive_bodies,
            self._cuff_site_ids,
            self._hinge_dofs,
            np.array([self.hinge_qpos[s] for s in SIDES]),
            self.scene.dof_index,
        )
        return tuple(np.ascontiguousarray(i, dtype=np.int64) for i in ids)

    def kernel_outputs(self) -> tuple[FloatArray, ...]:
        """The arrays `pneumatic_lumbar_step` writes: the mechanism's own (after `bind`).

        ``(attachment_forces, attachment_points, wrenches, robot buffer, actuator buffer,
        drive forces, robot_tau, actuator_tau)``.
        """
        return (*self._strap_outputs(), self._robot_tau, self._actuator_tau)

    def _strap_outputs(
        self,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """The arrays `lumbar_frame_forces` writes, in its order."""
        return (
            self.attachment_forces,
            self.attachment_points,
            self._wrenches,
            self._robot_qfrc,
            self._actuator_qfrc,
            self._drive_forces,
        )

    def hinge_angles(self, data: mujoco.MjData) -> FloatArray:
        """Flexion angle of each hinge, right then left [rad]."""
        qpos = data.qpos
        return np.array([qpos[self.hinge_qpos[s]] for s in SIDES])

    # ----------------------------------------------------------------- forces
    def apply_forces(self, data: mujoco.MjData, torques: FloatArray) -> None:
        """Apply the straps' forces and drive the hinges, as `lumbar_frame_forces` computes.

        Each strap is a spring-damper between a device point and a robot point,
        ``F = K Δp + C Δv`` on the robot at its anchor and ``−F`` on the device at the same
        point, so action and reaction balance; ``K = k I + (k_ax − k) a aᵀ``, ``a`` the robot
        link's z axis (the thigh's long axis for a cuff), likewise ``C``. The hinges take
        their torques; the actuators' share of the force on the robot is what a massless
        device in quasi-static balance would pass on: each cuff pushes its thigh, the frame
        the trunk, with the opposite force at the cuff. The robot's total and actuator parts
        are then available from `robot_generalized_forces`.

        Args:
            data: MuJoCo data, positions and velocities evaluated (after ``mj_step1``).
            torques: Generalized torque on each hinge angle, right then left [N·m].
        """
        lumbar_frame_forces(
            (data.site_xpos, data.xpos, data.xmat, data.cvel, data.subtree_com, data.cdof),
            data.qfrc_applied,
            self._chains,
            self._body_rootid,
            self._all_sites,
            self._all_bodies,
            self._all_roots,
            self._gain_table,
            self._group_rows,
            self._group_bodies,
            self._drive_bodies,
            self._cuff_site_ids,
            self._hinge_dofs,
            np.ascontiguousarray(torques, dtype=float),
            self._strap_outputs(),
        )
        scene = self.scene
        for qfrc, out in (
            (self._robot_qfrc, self._robot_tau),
            (self._actuator_qfrc, self._actuator_tau),
        ):
            pinocchio_generalized_into(qfrc, data.qpos, scene.free_joint, scene.dof_index, out)

    def robot_generalized_forces(self) -> tuple[FloatArray, FloatArray]:
        """Total and actuator generalized force on the robot of the last `apply_forces`.

        Pinocchio's convention; the mechanism's own arrays, overwritten by the next step.
        """
        return self._robot_tau, self._actuator_tau

    @property
    def attachment_columns(self) -> list[str]:
        """Truth columns of the strap forces on the robot, world axes [N]."""
        return [f"strap_{n}_f{a}_N" for n in self.attachment_names for a in "xyz"]
