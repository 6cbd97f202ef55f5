"""`fit_lumbar_device`: where a lumbar exoskeleton sits on a robot, and how strong its muscles are.

A lab fits a lumbar device to its wearer: hinges beside the hips, shoulder straps and a back pad
on the back, cuffs on the front of the thighs, muscles strong enough for the wearer's trunk. A
robot description may give the fit (JVRC-1's is the one its validated demo was built with);
otherwise `fit_lumbar_device` takes it from the robot's body dimensions, with all joints at
zero: the hip and shoulder joints, the trunk's, pelvis's and thighs' meshes, and the upper body's
gravity moment about the hips in the ``lift_start`` posture.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import RobotModelError
from exobench.robot.lumbar_device_fit import LumbarDeviceFit
from exobench.robot.mesh_file import read_mesh_file
from exobench.robot.model import RobotModel, load_robot_model
from exobench.robot.posture import PostureConfig
from exobench.robot.robot_config import wrist_loads

FloatArray = NDArray[np.float64]

GRAVITY_M_S2 = 9.81

REFERENCE_MUSCLE_DIAMETER_M = 0.032
"""The McKibben muscles' diameter on JVRC-1 [m] (the thesis's device, sized there)."""

REFERENCE_UPPER_BODY_MOMENT_NM = 91.6
"""JVRC-1's upper body's gravity moment about its hips in its ``lift_start`` posture with 2 kg at
each wrist [N·m]: what the reference muscles carry (`tests/robot/test_lumbar_device_fit.py`
checks it)."""

REFERENCE_WRIST_LOAD_FRACTION = 2.0 / 62.4
"""The reference load at each wrist as a share of the robot's mass: 2 kg on JVRC-1 [-]."""

HINGE_CLEARANCE_M = 0.04
"""How far outside the pelvis and thighs the hinges sit [m]."""

STRAP_CLEARANCE_M = 0.006
"""How far behind the back's surface the shoulder straps and back pad sit [m]."""

CUFF_CLEARANCE_M = 0.002
"""How far in front of the thigh's surface the cuffs sit [m]."""

BACK_PAD_HEIGHT_FRACTION = 0.52
"""Where the back pad sits between hip height (0) and shoulder height (1) [-]."""

CUFF_HEIGHT_FRACTION = 0.51
"""Where the cuffs sit along the thigh, from the hip (0) to the knee (1) [-]."""

FRAME_CENTER_BEHIND_PAD_M = (-0.045, 0.0, -0.02)
"""The back frame's centre of mass relative to the back pad, in the trunk frame [m]."""


def _link_vertices(robot: RobotModel, link: str) -> FloatArray:
    """The vertices of a link's meshes in its own frame (visual ones, else collision) [m]."""
    meshes = [m for m in robot.meshes if m.link == link and m.role == "visual"]
    meshes = meshes or [m for m in robot.meshes if m.link == link]
    if not meshes:
        raise RobotModelError(
            f"{robot.description.name}: link '{link}' has no mesh to fit the lumbar device to",
            hint="give lumbar_device in the robot description",
        )
    points = []
    for mesh in meshes:
        vertices = np.asarray(read_mesh_file(mesh.path).vertices, dtype=float) * mesh.scale
        points.append(vertices @ mesh.origin[:3, :3].T + mesh.origin[:3, 3])
    return np.concatenate(points)


def upper_body_moment_Nm(robot: RobotModel) -> float:
    """The upper body's gravity moment about the hips in ``lift_start``, reference loads [N·m].

    The upper body is everything the first waist joint carries (trunk, head, arms, the loads at
    the wrists); the moment is its weight times its centre of mass's lead on the hip joints'
    midpoint, in the sagittal plane: what the device's hinges, beside the hips, hold up. The
    loads are `REFERENCE_WRIST_LOAD_FRACTION` of the robot's own mass at each wrist (point masses
    it carries now left out), so a robot of half JVRC-1's mass lifts half the load.
    """
    waist = robot.description.joint_groups.get("waist", ())
    if not waist or set(robot.description.legs) != {"right", "left"}:
        raise RobotModelError(
            f"{robot.description.name} names no waist group or no legs",
            hint="give joint_groups.waist and legs in the robot description",
        )
    # The robot alone, whatever it carries now (the evaluation's loads, a device's mass).
    bare = load_robot_model(robot.description, fixed_base=robot.fixed_base)
    loaded = bare.with_point_masses(wrist_loads(REFERENCE_WRIST_LOAD_FRACTION * bare.total_mass_kg))
    posture = PostureConfig(name="lift_start").solve(loaded)
    model = loaded.pinocchio
    data = model.createData()
    pin.centerOfMass(model, data, posture.q, True)
    first = model.getJointId(waist[0])
    hips = np.mean(
        [
            data.oMi[model.getJointId(leg.hip)].translation
            for leg in loaded.description.legs.values()
        ],
        axis=0,
    )
    return abs(float(data.mass[first] * GRAVITY_M_S2 * (data.com[first][0] - hips[0])))


def fit_lumbar_device(robot: RobotModel) -> LumbarDeviceFit:
    """Fit the lumbar device to a robot from its body dimensions.

    With all joints at zero, in the trunk frame: each hinge at its hip pitch joint's height and
    depth (2 cm behind), `HINGE_CLEARANCE_M` outside the wider of pelvis and thigh; the shoulder
    straps on the back's surface, halfway out to the shoulder joints, 1 cm below them; the back
    pad on the spine at `BACK_PAD_HEIGHT_FRACTION` of the way from hips to shoulders; each cuff
    on the thigh's front surface at `CUFF_HEIGHT_FRACTION` of the way to the knee. The muscles'
    diameter grows with the square root of the upper body's gravity moment about the hips
    (`upper_body_moment_Nm`; a McKibben muscle's force goes with ``D₀²``), from the reference
    device on JVRC-1. On JVRC-1 this lands within about a
    centimetre of the fit its description gives.

    Args:
        robot: The robot (its description names ``trunk``, ``pelvis``, the thighs, legs, the
            left arm and the waist pitch joint).

    Returns:
        The fit.

    Raises:
        RobotModelError: If the description lacks a role the fit needs, or a link has no mesh.
    """
    description = robot.description
    needed = ("trunk", "pelvis", "left_thigh")
    missing = [role for role in needed if role not in description.frames]
    if missing or "left" not in description.legs or "left_arm" not in description.joint_groups:
        raise RobotModelError(
            f"{description.name}: fitting the lumbar device needs frames "
            f"{', '.join(needed)}, a left leg and a left_arm group",
            hint="add them to the robot description, or give lumbar_device",
        )
    model = robot.pinocchio
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.configuration(np.zeros(robot.n_joints)))
    trunk = data.oMf[robot.frame_id(robot.frame_name("trunk"))]

    def in_trunk(placement: pin.SE3, points: FloatArray) -> FloatArray:
        relative = trunk.actInv(placement)
        return np.asarray(points @ relative.rotation.T + relative.translation, dtype=float)

    def joint_in_trunk(name: str) -> FloatArray:
        return np.asarray(in_trunk(data.oMi[model.getJointId(name)], np.zeros((1, 3)))[0])

    leg = description.legs["left"]
    hip, knee = joint_in_trunk(leg.hip), joint_in_trunk(leg.knee)
    shoulder = joint_in_trunk(description.joint_groups["left_arm"][0])
    thigh_link = robot.frame_name("left_thigh")
    thigh_frame = data.oMf[robot.frame_id(thigh_link)]
    trunk_points = _link_vertices(robot, robot.frame_name("trunk"))
    pelvis_points = in_trunk(
        data.oMf[robot.frame_id(robot.frame_name("pelvis"))],
        _link_vertices(robot, robot.frame_name("pelvis")),
    )
    thigh_own = _link_vertices(robot, thigh_link)
    thigh_points = in_trunk(thigh_frame, thigh_own)

    back = float(trunk_points[:, 0].min()) - STRAP_CLEARANCE_M
    width = max(float(np.abs(pelvis_points[:, 1]).max()), float(thigh_points[:, 1].max()))
    hinge = (float(hip[0]) - 0.02, width + HINGE_CLEARANCE_M, float(hip[2]))
    shoulder_strap = (back, float(shoulder[1]) / 2.0, float(shoulder[2]) - 0.01)
    pad_height = float(hip[2] + BACK_PAD_HEIGHT_FRACTION * (shoulder[2] - hip[2]))
    back_pad = (back, 0.0, pad_height)
    # The cuff in the thigh's own frame: the thigh axis from hip to knee, the front surface.
    thigh_length = float(np.linalg.norm(knee - hip))
    hip_in_thigh = thigh_frame.actInv(data.oMi[model.getJointId(leg.hip)]).translation
    cuff_z = float(hip_in_thigh[2]) - CUFF_HEIGHT_FRACTION * thigh_length
    cuff = (float(thigh_own[:, 0].max()) + CUFF_CLEARANCE_M, 0.0, cuff_z)
    center = tuple(p + o for p, o in zip(back_pad, FRAME_CENTER_BEHIND_PAD_M, strict=True))
    ratio = upper_body_moment_Nm(robot) / REFERENCE_UPPER_BODY_MOMENT_NM
    return LumbarDeviceFit(
        hinge_in_trunk_m=hinge,
        shoulder_anchor_in_trunk_m=shoulder_strap,
        back_pad_anchor_in_trunk_m=back_pad,
        cuff_anchor_in_thigh_m=cuff,
        frame_center_in_trunk_m=(center[0], center[1], center[2]),
        muscle_diameter_m=REFERENCE_MUSCLE_DIAMETER_M * math.sqrt(ratio),
    )


_FITTED: dict[tuple[str, bool], LumbarDeviceFit] = {}
"""Fits already made, by description (JSON) and base: a device and its mechanism both ask."""


def lumbar_device_fit(robot: RobotModel) -> LumbarDeviceFit:
    """The robot description's fit of the lumbar device, else `fit_lumbar_device`'s."""
    given = robot.description.lumbar_device
    if given is not None:
        return given
    key = (robot.description.model_dump_json(), robot.fixed_base)
    if key not in _FITTED:
        _FITTED[key] = fit_lumbar_device(robot)
    return _FITTED[key]
