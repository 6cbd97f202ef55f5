"""The figures of a lift run: did it lift, how well it tracked, how close the observer came."""

from __future__ import annotations

from typing import Any

import numpy as np

from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_setup import LiftSetup
from exobench.experiments.sensor_table import sensor_columns
from exobench.motion.phases import MOVING, find_phases
from exobench.robot.model import RobotModel
from exobench.sim.fall_detection import detect_fall


def max_reversal(x: np.ndarray) -> float:
    """Largest drop of ``x`` below its running maximum [-]."""
    return float((np.maximum.accumulate(x) - x).max()) if x.size else 0.0


def lift_summary(
    robot: RobotModel,
    setup: LiftSetup,
    config: LiftRunConfig,
    series: np.ndarray,
    controller_log: np.ndarray,
    truth: np.ndarray,
    device_columns: tuple[str, ...],
    device_truth: np.ndarray,
) -> dict[str, Any]:
    """The figures of a lift run (see `LiftRunConfig`)."""
    columns = sensor_columns(robot)
    times, x = controller_log[:, 0], controller_log[:, 1]
    fall = detect_fall(truth)
    lift_rows = setup.reference.x_grid <= setup.lift_end_x + 1e-9
    peak_need = float(np.abs(setup.reference.values[lift_rows, 0]).max())
    waist = series[:-1, columns.index(f"jointTorques_{setup.joint}_Nm")]
    summary: dict[str, Any] = {
        "robot": robot.description.name,
        "controller": config.controller.type,
        "device": None if config.device is None else config.device.type,
        "load_kg_per_wrist": config.load_kg_per_wrist,
        "duration_s": config.duration_s,
        "fell": fall.fell,
        "fall_time_s": fall.time_s,
        "fall_reason": fall.reason,
        "x_final": float(x[-1]),
        "x_max": float(x.max()),
        "x_max_reversal": max_reversal(x),
        "lift_end_x": setup.lift_end_x,
        "waist_torque_peak_without_device_Nm": peak_need,
    }
    moving = np.flatnonzero(x > MOVING)
    lift = find_phases(times, x, setup.lift_end_x, None).get("lift")
    if lift is not None:
        summary["lift_start_s"], summary["lift_end_s"] = lift
        rising = (times >= lift[0]) & (times <= lift[1])
        summary["waist_torque_max_during_lift_Nm"] = float(np.abs(waist[rising]).max())
    else:
        summary["lift_start_s"] = None
        summary["lift_end_s"] = None
        summary["waist_torque_max_during_lift_Nm"] = None
    # Tracking: the reading at t_k against θ(x) commanded at t_{k-1}.
    path_index = robot.joint_indices(list(setup.path.joint_names))
    q = series[1:-1, [columns.index(f"jointAngles_{robot.joint_names[i]}_rad") for i in path_index]]
    wanted = setup.path.position(x[:-1])
    errors = np.degrees(q - wanted)
    after = slice(int(moving[0]), None) if moving.size else slice(0, 0)
    summary["tracking_rms_deg"] = (
        float(np.sqrt(np.mean(errors[after] ** 2))) if moving.size else None
    )
    column = f"device_tau_{setup.joint}_Nm"
    if device_columns and column in device_columns and moving.size:
        t_truth = device_truth[:, 0]
        truth_at = np.interp(times, t_truth, device_truth[:, device_columns.index(column)])
        window = slice(int(moving[0]), None)
        error = controller_log[window, 3] - truth_at[window]
        peak = float(np.abs(truth_at[window]).max())
        summary["observer_rms_error_Nm"] = float(np.sqrt(np.mean(error**2)))
        summary["observer_rms_error_pct"] = 100.0 * summary["observer_rms_error_Nm"] / peak
        summary["device_waist_torque_peak_truth_Nm"] = peak
    else:
        summary["observer_rms_error_pct"] = None
    return summary
