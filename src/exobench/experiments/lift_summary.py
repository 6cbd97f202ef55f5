"""`LiftSummary`: did the robot lift, how well it tracked, how close the observer came."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_setup import LiftSetup
from exobench.experiments.path_run import PathRunRecording
from exobench.experiments.run_figures import FallFigures, LoopFigures, SnapshotFigures
from exobench.experiments.sensor_table import sensor_columns
from exobench.motion.phases import MOVING, find_phases
from exobench.robot.model import RobotModel


def max_reversal(x: np.ndarray) -> float:
    """Largest drop of ``x`` below its running maximum [-]."""
    return float((np.maximum.accumulate(x) - x).max()) if x.size else 0.0


@dataclass(frozen=True)
class ObserverAccuracy:
    """The observer's ``τ̂_ast`` against the device's true torque on the assisted joint.

    Attributes:
        observer_rms_error_Nm: RMS error once the robot moves [N·m].
        observer_rms_error_pct: The same as % of the true peak.
        device_waist_torque_peak_truth_Nm: The true peak [N·m].
    """

    observer_rms_error_Nm: float
    observer_rms_error_pct: float
    device_waist_torque_peak_truth_Nm: float


@dataclass(frozen=True)
class LiftSummary:
    """The figures of a lift run.

    Attributes:
        robot: The robot's name.
        controller: The tracker.
        device: The device's type (None: none).
        load_kg_per_wrist: Mass at each wrist [kg].
        duration_s: Simulated time [s].
        fall: Whether it fell.
        x_final: Path parameter at the end [-].
        x_max: Its largest value [-].
        x_max_reversal: Largest drop below its running maximum [-].
        lift_end_x: Path parameter at the end of the lift [-].
        waist_torque_peak_without_device_Nm: Peak of ``f(x)`` over the lift [N·m].
        lift_start_s: When the lift started [s] (None: it did not lift).
        lift_end_s: When it ended [s].
        waist_torque_max_during_lift_Nm: Largest waist motor torque while lifting [N·m].
        tracking_rms_deg: RMS of measured minus commanded ``θ(x)`` once moving [deg].
        observer: The observer against the truth (None without a device or motion).
        loop: Warnings, wall time and real-time factor.
        control_step_us_median: Median duration of a control step [µs].
        control_step_us_p99: Its 99th percentile [µs].
        snapshot: The rendered strip (None: not asked for).
        strip_times_s: Times of the postures in the strip [s].
    """

    robot: str
    controller: str
    device: str | None
    load_kg_per_wrist: float
    duration_s: float
    fall: FallFigures
    x_final: float
    x_max: float
    x_max_reversal: float
    lift_end_x: float
    waist_torque_peak_without_device_Nm: float
    lift_start_s: float | None
    lift_end_s: float | None
    waist_torque_max_during_lift_Nm: float | None
    tracking_rms_deg: float | None
    observer: ObserverAccuracy | None
    loop: LoopFigures
    control_step_us_median: float
    control_step_us_p99: float
    snapshot: SnapshotFigures | None = None
    strip_times_s: tuple[float, ...] | None = None

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        data: dict[str, Any] = {
            "robot": self.robot,
            "controller": self.controller,
            "device": self.device,
            "load_kg_per_wrist": self.load_kg_per_wrist,
            "duration_s": self.duration_s,
            **self.fall.as_json(),
            "x_final": self.x_final,
            "x_max": self.x_max,
            "x_max_reversal": self.x_max_reversal,
            "lift_end_x": self.lift_end_x,
            "waist_torque_peak_without_device_Nm": self.waist_torque_peak_without_device_Nm,
            "lift_start_s": self.lift_start_s,
            "lift_end_s": self.lift_end_s,
            "waist_torque_max_during_lift_Nm": self.waist_torque_max_during_lift_Nm,
            "tracking_rms_deg": self.tracking_rms_deg,
        }
        if self.observer is not None:
            data["observer_rms_error_Nm"] = self.observer.observer_rms_error_Nm
            data["observer_rms_error_pct"] = self.observer.observer_rms_error_pct
            peak = self.observer.device_waist_torque_peak_truth_Nm
            data["device_waist_torque_peak_truth_Nm"] = peak
        else:
            data["observer_rms_error_pct"] = None
        data |= self.loop.as_json()
        data["control_step_us_median"] = self.control_step_us_median
        data["control_step_us_p99"] = self.control_step_us_p99
        if self.snapshot is not None:
            data |= self.snapshot.as_json()
        if self.strip_times_s is not None:
            data["strip_times_s"] = list(self.strip_times_s)
        return data


def _observer_accuracy(
    setup: LiftSetup, record: PathRunRecording, moving: np.ndarray
) -> ObserverAccuracy | None:
    run, log = record.run, record.controller_log
    column = f"device_tau_{setup.joint}_Nm"
    if column not in run.device_columns or not moving.size:
        return None
    truth = run.device_truth
    truth_at = np.interp(log[:, 0], truth[:, 0], truth[:, run.device_columns.index(column)])
    window = slice(int(moving[0]), None)
    error = log[window, 3] - truth_at[window]
    peak = float(np.abs(truth_at[window]).max())
    rms = float(np.sqrt(np.mean(error**2)))
    return ObserverAccuracy(rms, 100.0 * rms / peak, peak)


def summarize_lift(
    robot: RobotModel, setup: LiftSetup, config: LiftRunConfig, record: PathRunRecording
) -> LiftSummary:
    """The figures of a lift run (see `LiftRunConfig`).

    Args:
        robot: The robot model (loads included).
        setup: The controller side.
        config: The scenario.
        record: What the run recorded.

    Returns:
        The summary (no strip yet).
    """
    series, log, run = record.run.series, record.controller_log, record.run
    columns = sensor_columns(robot)
    times, x = log[:, 0], log[:, 1]
    lift_rows = setup.reference.x_grid <= setup.lift_end_x + 1e-9
    peak_need = float(np.abs(setup.reference.values[lift_rows, 0]).max())
    waist = series[:-1, columns.index(f"jointTorques_{setup.joint}_Nm")]
    moving = np.flatnonzero(x > MOVING)
    lift = find_phases(times, x, setup.lift_end_x, None).get("lift")
    torque_during_lift = None
    if lift is not None:
        rising = (times >= lift[0]) & (times <= lift[1])
        torque_during_lift = float(np.abs(waist[rising]).max())
    # Tracking: the reading at t_k against θ(x) commanded at t_{k-1}.
    path_index = robot.joint_indices(list(setup.path.joint_names))
    q = series[1:-1, [columns.index(f"jointAngles_{robot.joint_names[i]}_rad") for i in path_index]]
    errors = np.degrees(q - setup.path.position(x[:-1]))
    tracking = float(np.sqrt(np.mean(errors[int(moving[0]) :] ** 2))) if moving.size else None
    step_us = run.timing.step_us
    return LiftSummary(
        robot=robot.description.name,
        controller=config.controller.type,
        device=None if config.device is None else config.device.type,
        load_kg_per_wrist=config.load_kg_per_wrist,
        duration_s=config.duration_s,
        fall=FallFigures.of(run),
        x_final=float(x[-1]),
        x_max=float(x.max()),
        x_max_reversal=max_reversal(x),
        lift_end_x=setup.lift_end_x,
        waist_torque_peak_without_device_Nm=peak_need,
        lift_start_s=lift[0] if lift is not None else None,
        lift_end_s=lift[1] if lift is not None else None,
        waist_torque_max_during_lift_Nm=torque_during_lift,
        tracking_rms_deg=tracking,
        observer=_observer_accuracy(setup, record, moving),
        loop=LoopFigures.of(run, config.duration_s),
        control_step_us_median=float(np.median(step_us)),
        control_step_us_p99=float(np.percentile(step_us, 99)),
    )
