"""Standard-style indices for lumbar devices — approximations, labelled as such.

- Assist torque against trunk flexion angle for lowering, holding and raising, after JIS B 8456-1
  (which measures them on a dummy) and ISO 18646-4.
- Lumbar compression reduction from a single-equivalent-muscle model of the lumbar joint: the
  extensor force is the lumbar moment over a 5 cm moment arm, and the compression adds the
  component of the upper body's weight along the trunk, ``C = |M|/d + W cos φ``.

The robot's waist pitch joint stands for L5/S1; the trunk flexion angle is the forward pitch of
the trunk link from vertical, computed from the recorded joint angles with the feet flat.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from exobench.evaluation.metrics import ConditionTables
from exobench.robot.model import RobotModel

MOMENT_ARM_M = 0.05
GRAVITY_M_S2 = 9.81
BINS_DEG = np.arange(0.0, 70.0, 10.0)


def trunk_flexion_deg(robot: RobotModel, tables: ConditionTables) -> np.ndarray:
    """Forward pitch of the trunk from vertical along step 1 [deg]."""
    columns = tables.sensor_columns
    angles = [columns.index(f"jointAngles_{n}_rad") for n in robot.joint_names]
    trunk = robot.frame_id("trunk")
    sole = robot.frame_id("right_sole")
    # One model data for all rows (building one per sample cost more than the kinematics). With
    # the right sole flat on the floor the trunk's attitude is its rotation in the sole's frame,
    # whatever the base: one forward kinematics per sample, base at the origin.
    data = robot.create_data()
    out = np.zeros(tables.with_device.shape[0])
    for k, row in enumerate(tables.with_device[:, angles]):
        pin.framesForwardKinematics(robot.pinocchio, data, robot.configuration(row))
        rotation = data.oMf[sole].rotation.T @ data.oMf[trunk].rotation
        out[k] = np.degrees(np.arctan2(rotation[0, 2], rotation[2, 2]))
    return out


def upper_body_weight_N(robot: RobotModel) -> float:
    """Weight carried by the waist joint (its subtree, loads included) [N]."""
    joint = robot.description.waist_pitch_joint or ""
    model = robot.pinocchio
    data = robot.create_data()
    pin.centerOfMass(model, data, robot.configuration(np.zeros(robot.n_joints)), True)
    return float(data.mass[model.getJointId(joint)]) * GRAVITY_M_S2


@dataclass(frozen=True)
class FlexionBin:
    """The mean assist over a 10° bin of trunk flexion.

    Attributes:
        flexion_deg: The bin's centre [deg].
        assist_Nm: Mean waist assist in it [N·m].
        samples: Control periods in it.
    """

    flexion_deg: float
    assist_Nm: float
    samples: int


@dataclass(frozen=True)
class LumbarCompression:
    """The lumbar compression estimate of a phase, without and with the device.

    Attributes:
        mean_without_N: Mean compression without the device [N].
        mean_with_N: Mean compression with it [N].
        reduction_pct: Reduction of the mean [%].
        peak_without_N: Peak without the device [N].
        peak_with_N: Peak with it [N].
    """

    mean_without_N: float
    mean_with_N: float
    reduction_pct: float
    peak_without_N: float
    peak_with_N: float


@dataclass(frozen=True)
class LumbarIndices:
    """Standard-style indices of a lumbar device on the robot.

    Attributes:
        label: What they approximate.
        moment_arm_m: The erector spinae's moment arm about L5/S1 [m].
        upper_body_weight_N: Weight above the waist joint [N].
        assist_vs_trunk_flexion: Mean assist per flexion bin, per phase (raising, ...).
        lumbar_compression: Compression without and with the device, per phase.
    """

    label: str
    moment_arm_m: float
    upper_body_weight_N: float
    assist_vs_trunk_flexion: dict[str, list[FlexionBin]]
    lumbar_compression: dict[str, LumbarCompression]

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds them."""
        return asdict(self)


def lumbar_indices(
    robot: RobotModel, tables: ConditionTables, phases: dict[str, tuple[float, float]]
) -> LumbarIndices:
    """Assist against trunk flexion per phase and the lumbar compression reduction."""
    joint = robot.description.waist_pitch_joint or ""
    times = tables.assist[:, 0]
    flexion = trunk_flexion_deg(robot, tables)
    assist = tables.assist[:, 1 + robot.joint_names.index(joint)]
    with_device = tables.torque(tables.with_device, joint)
    without_device = tables.torque(tables.without_device, joint)
    weight = upper_body_weight_N(robot)
    names = {"lift": "raising", "hold": "holding", "lower": "lowering"}
    by_angle: dict[str, list[FlexionBin]] = {}
    compression: dict[str, LumbarCompression] = {}
    for phase, (t0, t1) in phases.items():
        window = (times >= t0) & (times <= t1)
        if not window.any():
            continue
        rows = []
        for low in BINS_DEG:
            inside = window & (flexion >= low) & (flexion < low + 10.0)
            if inside.sum() >= 3:
                rows.append(
                    FlexionBin(float(low + 5.0), float(assist[inside].mean()), int(inside.sum()))
                )
        by_angle[names.get(phase, phase)] = rows
        cosine = np.cos(np.radians(flexion[window]))
        c_with = np.abs(with_device[window]) / MOMENT_ARM_M + weight * cosine
        c_without = np.abs(without_device[window]) / MOMENT_ARM_M + weight * cosine
        compression[names.get(phase, phase)] = LumbarCompression(
            mean_without_N=float(c_without.mean()),
            mean_with_N=float(c_with.mean()),
            reduction_pct=100.0 * float((c_without.mean() - c_with.mean()) / c_without.mean()),
            peak_without_N=float(c_without.max()),
            peak_with_N=float(c_with.max()),
        )
    return LumbarIndices(
        label="approximations of JIS B 8456-1 and ISO 18646-4 (robot, not a standard dummy)",
        moment_arm_m=MOMENT_ARM_M,
        upper_body_weight_N=weight,
        assist_vs_trunk_flexion=by_angle,
        lumbar_compression=compression,
    )
