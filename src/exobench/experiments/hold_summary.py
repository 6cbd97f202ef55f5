"""`HoldSummary`: the figures of a hold run, the static check of the device's torque included.

Settled on and off, the change of each servo torque is minus the change of the device's
generalized force on that joint (statics: ``τ_servo + τ_dev = g(q)`` at the waist and hips,
whose rows carry no contact force).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.run_figures import FallFigures, LoopFigures, SnapshotFigures
from exobench.experiments.scenario import ScenarioRun
from exobench.experiments.sensor_table import sensor_columns
from exobench.experiments.settle_windows import (
    SETTLE_WINDOW_S,
    device_schedule,
    settle_windows,
    window_mean,
)
from exobench.experiments.stand_summary import GRAVITY_M_S2
from exobench.robot.model import RobotModel

Window = tuple[float, float]


@dataclass(frozen=True)
class JointStaticCheck:
    """One joint's servo torque against the device's torque, settled on minus settled off.

    Attributes:
        servo_torque_change_Nm: Change of the servo torque [N·m] (None: no window or device).
        device_torque_truth_Nm: Change of the device's generalized force on the joint [N·m].
        device_actuator_torque_Nm: The actuators' part, settled on [N·m] (None likewise).
        static_check_error_pct: ``|servo + device| / |device|`` [%] (None where the device
            exerts nothing).
    """

    servo_torque_change_Nm: float | None = None
    device_torque_truth_Nm: float | None = None
    device_actuator_torque_Nm: float | None = None
    static_check_error_pct: float | None = None

    def as_json(self, key: str) -> dict[str, Any]:
        """The joint's keys in ``summary.json`` (``waist_servo_torque_change_Nm``, ...)."""
        data: dict[str, Any] = {
            f"{key}_servo_torque_change_Nm": self.servo_torque_change_Nm,
            f"device_{key}_torque_truth_Nm": self.device_torque_truth_Nm,
        }
        if self.servo_torque_change_Nm is not None:
            data[f"device_{key}_actuator_torque_Nm"] = self.device_actuator_torque_Nm
            data[f"{key}_static_check_error_pct"] = self.static_check_error_pct
        return data


@dataclass(frozen=True)
class HoldSummary:
    """The figures of a hold run.

    Attributes:
        robot: The robot's name.
        posture: The posture's name.
        posture_angles_rad: Its angles [rad].
        device: The device's type (None: none).
        device_mass_kg: The device's frame mass [kg].
        load_kg_per_wrist: Mass held at each wrist [kg].
        duration_s: Simulated time [s].
        fall: Whether it fell.
        robot_weight_N: The robot's weight with its loads [N].
        device_weight_N: The device's weight [N].
        foot_force_sum_last_1s_N: Mean vertical foot force over the last second [N].
        foot_force_minus_robot_weight_N: That minus the robot's weight [N].
        settled_on_window_s: Window over which the device is settled on [s].
        settled_off_window_s: Window over which it is settled off [s].
        joints: The static check by key (``waist``, ``hip_right``, ``hip_left``).
        peak_pressure_MPa: A pneumatic device's peak pressure [MPa].
        peak_hinge_torques_Nm: Peak extension torque of each hinge, by its truth column [N·m].
        loop: Warnings, wall time and real-time factor.
        snapshot: The rendered picture (None: not asked for).
    """

    robot: str
    posture: str
    posture_angles_rad: dict[str, float]
    device: str | None
    device_mass_kg: float
    load_kg_per_wrist: float
    duration_s: float
    fall: FallFigures
    robot_weight_N: float
    device_weight_N: float
    foot_force_sum_last_1s_N: float
    foot_force_minus_robot_weight_N: float
    settled_on_window_s: Window | None
    settled_off_window_s: Window | None
    joints: dict[str, JointStaticCheck]
    loop: LoopFigures
    peak_pressure_MPa: float | None = None
    peak_hinge_torques_Nm: dict[str, float] = field(default_factory=dict)
    snapshot: SnapshotFigures | None = None

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        data: dict[str, Any] = {
            "robot": self.robot,
            "posture": self.posture,
            "posture_angles_rad": self.posture_angles_rad,
            "device": self.device,
            "device_mass_kg": self.device_mass_kg,
            "load_kg_per_wrist": self.load_kg_per_wrist,
            "duration_s": self.duration_s,
            **self.fall.as_json(),
            "robot_weight_N": self.robot_weight_N,
            "device_weight_N": self.device_weight_N,
            "foot_force_sum_last_1s_N": self.foot_force_sum_last_1s_N,
            "foot_force_minus_robot_weight_N": self.foot_force_minus_robot_weight_N,
            "settled_on_window_s": self.settled_on_window_s,
            "settled_off_window_s": self.settled_off_window_s,
        }
        for key, check in self.joints.items():
            data |= check.as_json(key)
        if self.peak_pressure_MPa is not None:
            data["peak_pressure_MPa"] = self.peak_pressure_MPa
        data |= {f"peak_{name}": value for name, value in self.peak_hinge_torques_Nm.items()}
        data |= self.loop.as_json()
        if self.snapshot is not None:
            data |= self.snapshot.as_json()
        return data


def _static_check(
    run: ScenarioRun, joint: str, servo_column: int, on: Window, off: Window
) -> JointStaticCheck:
    series, device_truth, device_columns = run.series, run.device_truth, run.device_columns
    servo = series[:, servo_column]
    device = device_truth[:, device_columns.index(f"device_tau_{joint}_Nm")]
    actuator = device_truth[:, device_columns.index(f"device_actuator_tau_{joint}_Nm")]
    t_sensor, t_truth = series[:, 0], device_truth[:, 0]
    change = window_mean(t_sensor, servo, on) - window_mean(t_sensor, servo, off)
    truth_change = window_mean(t_truth, device, on) - window_mean(t_truth, device, off)
    return JointStaticCheck(
        servo_torque_change_Nm=change,
        device_torque_truth_Nm=truth_change,
        device_actuator_torque_Nm=window_mean(t_truth, actuator, on),
        static_check_error_pct=(
            100.0 * abs(change + truth_change) / abs(truth_change) if truth_change else None
        ),
    )


def summarize_hold(robot: RobotModel, config: HoldConfig, run: ScenarioRun) -> HoldSummary:
    """The figures of a hold run.

    Args:
        robot: The robot model (loads included).
        config: The experiment.
        run: The run.

    Returns:
        The summary (no snapshot yet).
    """
    series, device_truth, device_columns = run.series, run.device_truth, run.device_columns
    columns = sensor_columns(robot)
    device_mass = getattr(getattr(config.device, "frame", None), "mass_kg", 0.0)
    fz = series[:, [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]].sum(axis=1)
    last = series[:, 0] >= config.duration_s - SETTLE_WINDOW_S
    robot_weight = robot.total_mass_kg * GRAVITY_M_S2
    on, off = settle_windows(device_schedule(config.device), config.duration_s)
    named = {"waist": robot.description.waist_pitch_joint}
    named |= {f"hip_{side}": leg.hip for side, leg in robot.description.legs.items()}
    joints: dict[str, JointStaticCheck] = {}
    for key, joint in named.items():
        if joint is None:
            continue
        if on is None or off is None or config.device is None:
            joints[key] = JointStaticCheck()
            continue
        servo_column = columns.index(f"jointTorques_{joint}_Nm")
        joints[key] = _static_check(run, joint, servo_column, on, off)
    hinges = {
        name: float(device_truth[:, device_columns.index(name)].max())
        for name in (f"hinge_{side}_extension_torque_Nm" for side in ("right", "left"))
        if name in device_columns
    }
    pressure = (
        float(device_truth[:, device_columns.index("pressure_MPa")].max())
        if "pressure_MPa" in device_columns
        else None
    )
    return HoldSummary(
        robot=robot.description.name,
        posture=config.posture.name,
        posture_angles_rad=config.posture.values(robot.description),
        device=None if config.device is None else config.device.type,
        device_mass_kg=device_mass,
        load_kg_per_wrist=config.load_kg_per_wrist,
        duration_s=config.duration_s,
        fall=FallFigures.of(run),
        robot_weight_N=robot_weight,
        device_weight_N=device_mass * GRAVITY_M_S2,
        foot_force_sum_last_1s_N=float(fz[last].mean()),
        foot_force_minus_robot_weight_N=float(fz[last].mean()) - robot_weight,
        settled_on_window_s=on,
        settled_off_window_s=off,
        joints=joints,
        loop=LoopFigures.of(run, config.duration_s),
        peak_pressure_MPa=pressure,
        peak_hinge_torques_Nm=hinges,
    )
