"""The MuJoCo scene: the robot from the same URDF and point masses as `RobotModel`, and the world.

What is added to the URDF: a free joint (or a weld to a stand), a floor, a box under each foot
(the sole plate, carrying the ankle F/T sensor so that the sensor reads the ground reaction
alone), position servos on every joint, joint armature/damping/friction, and the sensors behind
the `Robot` protocol. Robot meshes are visual only; the soles are the robot's contact geometry.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import SimulationError, UnknownFrameError, UnknownJointError, format_choices
from exobench.robot.model import RobotModel
from exobench.robot.servo_gains import ServoGains
from exobench.robot.urdf import parse_urdf
from exobench.sim.config import SimConfig
from exobench.sim.device import SimulatedDevice
from exobench.sim.mesh_cache import mujoco_mesh

IntArray = NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled MuJoCo scene and the index maps between it and the `RobotModel`.

    Attributes:
        robot: The robot model the scene was built from.
        config: The simulation config.
        spec: The MuJoCo spec (kept to export the scene as MJCF for rendering).
        model: The compiled MuJoCo model.
        qpos_index: ``qpos`` address of each robot joint, in `RobotModel.joint_names` order.
        dof_index: ``qvel`` address of each robot joint.
        actuator_index: Actuator id of each robot joint.
        kp: Servo proportional gain of each joint [N·m/rad].
        kd: Servo derivative gain of each joint [N·m·s/rad].
        effort_limit: Servo saturation of each joint [N·m].
        sole_geoms: Geom id of each sole box by side.
        root_body: Id of the robot's root body.
        free_joint: Whether the base has a free joint.
        devices: The devices the robot wears (bound to this scene).
    """

    robot: RobotModel
    config: SimConfig
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    qpos_index: IntArray
    dof_index: IntArray
    actuator_index: IntArray
    kp: NDArray[np.float64]
    kd: NDArray[np.float64]
    effort_limit: NDArray[np.float64]
    sole_geoms: dict[str, int]
    root_body: int
    free_joint: bool
    devices: tuple[SimulatedDevice, ...] = ()

    def sensor_slice(self, name: str) -> slice:
        """The ``sensordata`` slice of a named MuJoCo sensor."""
        sensor = self.model.sensor(name)
        start = int(sensor.adr[0])
        return slice(start, start + int(sensor.dim[0]))


def servo_gains(robot: RobotModel, config: SimConfig, joint: str) -> ServoGains:
    """The servo gains of one joint (`ServoConfig`'s order).

    Per joint, else the config's first group that holds it, else the description's, else the
    config's default.
    """
    servo = config.servo
    if joint in servo.joints:
        return servo.joints[joint]
    groups = robot.description.joint_groups
    for by_group in (servo.groups, robot.description.servo_gains):
        for group, gains in by_group.items():
            if joint in groups.get(group, ()):
                return gains
    return servo.default


def _check_names(robot: RobotModel, config: SimConfig) -> None:
    for name in (*config.servo.joints, *config.joints.joints):
        robot.joint_index(name)
    groups = robot.description.joint_groups
    for group in config.servo.groups:
        if group not in groups and robot.description.joint_groups:
            raise UnknownJointError(
                f"servo gains given for unknown joint group '{group}'",
                hint=f"valid groups: {format_choices(sorted(groups))}",
            )


def _mujoco_urdf(robot: RobotModel) -> str:
    """The robot's URDF rewritten for MuJoCo: converted meshes, no collision meshes, no fusing."""
    root = parse_urdf(robot.urdf_path)
    resolved = {(m.link, m.uri): m.path for m in robot.meshes}
    for link in root.iter("link"):
        for collision in list(link.findall("collision")):
            link.remove(collision)
        for mesh in link.iter("mesh"):
            source = resolved[(link.get("name", ""), mesh.get("filename", ""))]
            mesh.set("filename", str(mujoco_mesh(source)))
    for old in root.findall("mujoco"):
        root.remove(old)
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(
        extension,
        "compiler",
        {"fusestatic": "false", "discardvisual": "false", "strippath": "false"},
    )
    return ET.tostring(root, encoding="unicode")


def _frame_in_link(robot: RobotModel, frame: str, link: str) -> pin.SE3:
    """Placement of a Pinocchio frame relative to a link frame on the same joint."""
    model = robot.pinocchio
    f = model.frames[robot.frame_id(frame)]
    b = model.frames[robot.frame_id(link)]
    if f.parentJoint != b.parentJoint:
        raise UnknownFrameError(f"frame '{frame}' is not rigidly attached to link '{link}'")
    return b.placement.inverse() * f.placement


def _quat_wxyz(rotation: NDArray[np.float64]) -> list[float]:
    quat = pin.Quaternion(rotation)
    return [quat.w, quat.x, quat.y, quat.z]


def _robot_spec(robot: RobotModel, config: SimConfig) -> tuple[mujoco.MjSpec, mujoco.MjsBody]:
    """The robot's URDF as a MuJoCo spec: options, the free joint or the fixed base height."""
    try:
        spec = mujoco.MjSpec.from_string(_mujoco_urdf(robot))
    except ValueError as error:
        raise SimulationError(f"MuJoCo cannot read {robot.urdf_path}: {error}") from None
    spec.modelname = robot.description.name
    spec.option.timestep = config.physics_dt_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.stat.extent = 1.5
    spec.stat.center = [0.0, 0.0, 0.8]

    base_name = robot.pinocchio.frames[1 if robot.fixed_base else 2].name
    base_body = spec.body(robot.description.frames.get("base", base_name))
    if base_body is None:
        raise SimulationError(f"the URDF's root link '{base_name}' is not a MuJoCo body")
    if robot.fixed_base:
        base_body.pos = [0.0, 0.0, config.base_height_m]
    else:
        base_body.add_freejoint(name="base_free_joint")
    return spec, base_body


def _add_world(spec: mujoco.MjSpec, config: SimConfig) -> None:
    """Floor, sky and lights; the robot's meshes made visual only (the soles carry contact)."""
    world = spec.worldbody
    checker = spec.add_texture(
        name="floor_checker",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.82, 0.84, 0.86],
        rgb2=[0.70, 0.72, 0.75],
        width=256,
        height=256,
    )
    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.92, 0.94, 0.97],
        rgb2=[0.55, 0.62, 0.72],
        width=256,
        height=256,
    )
    spec.add_material(name="floor", texrepeat=[8, 8], textures=["", checker.name])
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[5.0, 5.0, 0.05],
        material="floor",
        friction=[config.contact.friction, 0.005, 0.0001],
    )
    world.add_light(pos=[1.5, -1.5, 3.0], dir=[-0.5, 0.5, -1.0], diffuse=[0.7, 0.7, 0.7])
    world.add_light(pos=[-1.0, 1.0, 3.0], dir=[0.3, -0.3, -1.0], diffuse=[0.4, 0.4, 0.4])

    # Robot meshes are visual only: the soles below are the contact geometry.
    for geom in spec.geoms:
        if geom.name != "floor":
            geom.contype = 0
            geom.conaffinity = 0
            geom.group = 1


def _add_soles(spec: mujoco.MjSpec, robot: RobotModel, config: SimConfig) -> None:
    """A sole plate under each foot, carrying the ankle F/T sensor and the contact box."""
    sensor_roles = {"right": "right_ft_sensor", "left": "left_ft_sensor"}
    for side, sole in robot.soles.items():
        foot = spec.body(sole.link)
        sensor_frame = robot.description.frames.get(sensor_roles.get(side, ""), sole.link)
        sensor_in_link = _frame_in_link(robot, sensor_frame, sole.link)
        plate = foot.add_body(
            name=f"{side}_sole_plate",
            pos=list(sensor_in_link.translation),
            quat=_quat_wxyz(sensor_in_link.rotation),
        )
        center_in_plate = sensor_in_link.inverse().act(np.asarray(sole.center_m, float))
        thickness = config.contact.sole_thickness_m
        plate.add_geom(
            name=f"{side}_sole",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[sole.half_extents_m[0], sole.half_extents_m[1], thickness / 2],
            pos=list(center_in_plate + np.array([0.0, 0.0, thickness / 2])),
            friction=[config.contact.friction, 0.005, 0.0001],
            rgba=[0.15, 0.15, 0.15, 1.0],
            group=2,
            mass=0.0,
        )
        plate.add_site(name=f"{side}_ft_site")
        spec.add_sensor(
            name=f"{side}_ft_force",
            type=mujoco.mjtSensor.mjSENS_FORCE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{side}_ft_site",
        )
        spec.add_sensor(
            name=f"{side}_ft_torque",
            type=mujoco.mjtSensor.mjSENS_TORQUE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{side}_ft_site",
        )
    if config.fixed_base and len(robot.soles) == 2:
        # A robot on a stand touches nothing (a calibration sweeps its legs freely); its soles'
        # boxes, the only robot geoms with contact, must not meet each other either.
        spec.add_exclude(bodyname1="right_sole_plate", bodyname2="left_sole_plate")


def _add_point_masses(spec: mujoco.MjSpec, robot: RobotModel) -> None:
    """The model's point masses (loads, a device's mass) as bodies on their links."""
    for mass in robot.point_masses:
        frame_name = robot.description.frames.get(mass.frame, mass.frame)
        parent = spec.body(frame_name)
        if parent is None:
            raise UnknownFrameError(
                f"point mass '{mass.name}': '{frame_name}' is not a link of the robot",
                hint="attach point masses to URDF links",
            )
        body = parent.add_body(name=mass.name, pos=list(mass.offset_m))
        body.explicitinertial = True
        body.ipos = [0.0, 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.mass = mass.mass_kg
        body.inertia = [mass.sphere_inertia_kgm2] * 3
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[0.03, 0, 0],
            rgba=[0.85, 0.25, 0.2, 1.0],
            contype=0,
            conaffinity=0,
            group=1,
            mass=0.0,
        )


def _add_imu(spec: mujoco.MjSpec, robot: RobotModel) -> None:
    """The base gyro and accelerometer, where the description names their frames."""
    imu = {
        "imu_gyrometer": (mujoco.mjtSensor.mjSENS_GYRO, "base_gyro"),
        "imu_accelerometer": (mujoco.mjtSensor.mjSENS_ACCELEROMETER, "base_accelerometer"),
    }
    for role, (sensor_type, name) in imu.items():
        frame = robot.description.frames.get(role)
        if frame is None:
            continue
        body = spec.body(frame)
        if body is None:
            raise UnknownFrameError(f"IMU frame '{frame}' is not a link of the robot")
        body.add_site(name=f"{name}_site")
        spec.add_sensor(
            name=name,
            type=sensor_type,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{name}_site",
        )


def _add_servos(
    spec: mujoco.MjSpec, robot: RobotModel, config: SimConfig
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Joint dynamics, a torque motor and the encoder, velocity and torque sensors per joint.

    Returns:
        The servo gains ``kp`` [N·m/rad], ``kd`` [N·m·s/rad] and the effort limits [N·m].
    """
    effort = robot.joint_effort_limits()
    kp = np.zeros(robot.n_joints)
    kd = np.zeros(robot.n_joints)
    for i, name in enumerate(robot.joint_names):
        joint = spec.joint(name)
        if joint is None:
            raise SimulationError(f"joint '{name}' of the robot model is missing in MuJoCo")
        dynamics = config.joints.of(name)
        joint.armature = dynamics.armature_kgm2
        joint.damping = [dynamics.damping_Nms_per_rad, 0.0, 0.0]
        joint.frictionloss = dynamics.frictionloss_Nm
        gains = servo_gains(robot, config, name)
        kp[i], kd[i] = gains.kp_Nm_per_rad, gains.kd_Nms_per_rad
        # A torque motor: the PD law runs in `JointServo` at the physics rate.
        spec.add_actuator(
            name=f"{name}_servo",
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            biastype=mujoco.mjtBias.mjBIAS_NONE,
            gainprm=[1.0] + [0.0] * 9,
            forcelimited=1,
            forcerange=[-effort[i], effort[i]],
        )
        spec.add_sensor(
            name=f"{name}_pos",
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=name,
        )
        spec.add_sensor(
            name=f"{name}_vel",
            type=mujoco.mjtSensor.mjSENS_JOINTVEL,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=name,
        )
        spec.add_sensor(
            name=f"{name}_torque",
            type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=f"{name}_servo",
        )

    return kp, kd, effort


def build_scene(
    robot: RobotModel,
    config: SimConfig | None = None,
    devices: tuple[SimulatedDevice, ...] | list[SimulatedDevice] = (),
) -> Scene:
    """Build and compile the MuJoCo scene of a robot.

    Args:
        robot: The robot model (its point masses become MuJoCo bodies).
        config: The simulation config; defaults when omitted.
        devices: Devices the robot wears; they add their bodies and are bound to the scene.

    Returns:
        The compiled scene.

    Raises:
        UnknownJointError: If the config names joints or groups the robot lacks.
        SimulationError: If MuJoCo cannot compile the scene.
    """
    config = config or SimConfig()
    if config.fixed_base != robot.fixed_base:
        raise SimulationError(
            "the robot model and the simulation disagree on the base "
            f"(model fixed_base={robot.fixed_base}, sim fixed_base={config.fixed_base})",
            hint="load the robot model with the same fixed_base as the sim config",
        )
    _check_names(robot, config)
    spec, base_body = _robot_spec(robot, config)
    _add_world(spec, config)
    _add_soles(spec, robot, config)
    _add_point_masses(spec, robot)
    _add_imu(spec, robot)
    kp, kd, effort = _add_servos(spec, robot, config)
    for device in devices:
        device.add_to_spec(spec)

    try:
        model = spec.compile()
    except ValueError as error:
        raise SimulationError(f"MuJoCo cannot compile the scene: {error}") from None

    names = robot.joint_names
    scene = Scene(
        robot=robot,
        config=config,
        spec=spec,
        model=model,
        qpos_index=np.array([model.joint(n).qposadr[0] for n in names], dtype=np.int64),
        dof_index=np.array([model.joint(n).dofadr[0] for n in names], dtype=np.int64),
        actuator_index=np.array([model.actuator(f"{n}_servo").id for n in names], dtype=np.int64),
        kp=kp,
        kd=kd,
        effort_limit=effort,
        sole_geoms={side: model.geom(f"{side}_sole").id for side in robot.soles},
        root_body=model.body(base_body.name).id,
        free_joint=not robot.fixed_base,
        devices=tuple(devices),
    )
    for device in devices:
        device.bind(scene)
    return scene
