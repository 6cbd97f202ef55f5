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

from typing import Any

import numpy as np
import pinocchio as pin

from exobench.evaluation.metrics import ConditionTables
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.model import RobotModel

MOMENT_ARM_M = 0.05
GRAVITY_M_S2 = 9.81
BINS_DEG = np.arange(0.0, 70.0, 10.0)


def trunk_flexion_deg(robot: RobotModel, tables: ConditionTables) -> np.ndarray:
    """Forward pitch of the trunk from vertical along step 1 [deg]."""
    columns = tables.sensor_columns
    angles = [columns.index(f"jointAngles_{n}_rad") for n in robot.joint_names]
    trunk = robot.frame_id("trunk")
    data = robot.create_data()
    out = np.zeros(tables.with_device.shape[0])
    for k, row in enumerate(tables.with_device[:, angles]):
        q = configuration_with_foot_fixed(robot, row, "right_sole", pin.SE3.Identity())
        pin.framesForwardKinematics(robot.pinocchio, data, q)
        rotation = data.oMf[trunk].rotation
        out[k] = np.degrees(np.arctan2(rotation[0, 2], rotation[2, 2]))
    return out


def upper_body_weight_N(robot: RobotModel) -> float:
    """Weight carried by the waist joint (its subtree, loads included) [N]."""
    joint = robot.description.waist_pitch_joint or ""
    model = robot.pinocchio
    data = robot.create_data()
    pin.centerOfMass(model, data, robot.configuration(np.zeros(robot.n_joints)), True)
    return float(data.mass[model.getJointId(joint)]) * GRAVITY_M_S2


def lumbar_indices(
    robot: RobotModel, tables: ConditionTables, phases: dict[str, tuple[float, float]]
) -> dict[str, Any]:
    """Assist against trunk flexion per phase and the lumbar compression reduction."""
    joint = robot.description.waist_pitch_joint or ""
    times = tables.assist[:, 0]
    flexion = trunk_flexion_deg(robot, tables)
    assist = tables.assist[:, 1 + robot.joint_names.index(joint)]
    with_device = tables.torque(tables.with_device, joint)
    without_device = tables.torque(tables.without_device, joint)
    weight = upper_body_weight_N(robot)
    names = {"lift": "raising", "hold": "holding", "lower": "lowering"}
    by_angle: dict[str, list[dict[str, float]]] = {}
    compression: dict[str, dict[str, float]] = {}
    for phase, (t0, t1) in phases.items():
        window = (times >= t0) & (times <= t1)
        if not window.any():
            continue
        rows = []
        for low in BINS_DEG:
            inside = window & (flexion >= low) & (flexion < low + 10.0)
            if inside.sum() >= 3:
                rows.append(
                    {
                        "flexion_deg": float(low + 5.0),
                        "assist_Nm": float(assist[inside].mean()),
                        "samples": int(inside.sum()),
                    }
                )
        by_angle[names.get(phase, phase)] = rows
        cosine = np.cos(np.radians(flexion[window]))
        c_with = np.abs(with_device[window]) / MOMENT_ARM_M + weight * cosine
        c_without = np.abs(without_device[window]) / MOMENT_ARM_M + weight * cosine
        compression[names.get(phase, phase)] = {
            "mean_without_N": float(c_without.mean()),
            "mean_with_N": float(c_with.mean()),
            "reduction_pct": 100.0 * float((c_without.mean() - c_with.mean()) / c_without.mean()),
            "peak_without_N": float(c_without.max()),
            "peak_with_N": float(c_with.max()),
        }
    return {
        "label": "approximations of JIS B 8456-1 and ISO 18646-4 (robot, not a standard dummy)",
        "moment_arm_m": MOMENT_ARM_M,
        "upper_body_weight_N": weight,
        "assist_vs_trunk_flexion": by_angle,
        "lumbar_compression": compression,
    }
