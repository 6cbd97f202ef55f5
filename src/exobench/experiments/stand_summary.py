"""`StandSummary`: the figures of a standing run (``summary.json`` of ``exobench sim stand``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from exobench.experiments.run_figures import FallFigures, LoopFigures, SnapshotFigures
from exobench.experiments.scenario import ScenarioRun
from exobench.experiments.sensor_table import sensor_columns
from exobench.robot.model import RobotModel
from exobench.sim.ground_truth import TRUTH_COLUMNS

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class StandSummary:
    """The figures of a standing run.

    Attributes:
        robot: The robot's name.
        duration_s: Simulated time [s].
        load_kg_per_wrist: Mass held at each wrist [kg].
        total_mass_kg: The robot's mass with its loads [kg].
        fall: Whether it fell.
        com_drift_m: Largest horizontal drift of the centre of mass [m].
        foot_force_sum_last_1s_N: Mean vertical foot force over the last second [N].
        weight_N: The robot's weight with its loads [N].
        foot_force_weight_error_pct: Foot force minus weight, % of weight.
        max_abs_joint_torque_Nm: Largest joint torque reported [N·m].
        loop: Warnings, wall time and real-time factor.
        snapshot: The rendered picture (None: not asked for).
    """

    robot: str
    duration_s: float
    load_kg_per_wrist: float
    total_mass_kg: float
    fall: FallFigures
    com_drift_m: float
    foot_force_sum_last_1s_N: float
    weight_N: float
    foot_force_weight_error_pct: float
    max_abs_joint_torque_Nm: float
    loop: LoopFigures
    snapshot: SnapshotFigures | None = None

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        return {
            "robot": self.robot,
            "duration_s": self.duration_s,
            "load_kg_per_wrist": self.load_kg_per_wrist,
            "total_mass_kg": self.total_mass_kg,
            **self.fall.as_json(),
            "com_drift_m": self.com_drift_m,
            "foot_force_sum_last_1s_N": self.foot_force_sum_last_1s_N,
            "weight_N": self.weight_N,
            "foot_force_weight_error_pct": self.foot_force_weight_error_pct,
            "max_abs_joint_torque_Nm": self.max_abs_joint_torque_Nm,
            "wall_time_s": self.loop.wall_time_s,
            "realtime_factor": self.loop.realtime_factor,
            "mujoco_warnings": self.loop.mujoco_warnings,
            **(self.snapshot.as_json() if self.snapshot else {}),
        }


def summarize_stand(
    robot: RobotModel, run: ScenarioRun, duration_s: float, load_kg_per_wrist: float
) -> StandSummary:
    """The figures of a standing run.

    Args:
        robot: The robot model (loads included).
        run: The run.
        duration_s: Its simulated time [s].
        load_kg_per_wrist: Mass at each wrist [kg].

    Returns:
        The summary (no snapshot yet).
    """
    series, truth = run.series, run.truth
    col = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
    com = truth[:, [col["com_x_m"], col["com_y_m"]]]
    drift = np.linalg.norm(com - com[0], axis=1)
    columns = sensor_columns(robot)
    fz = [columns.index(f"{side}FootWrench_fz_N") for side in robot.soles]
    last_second = series[:, 0] >= series[-1, 0] - 1.0
    foot_load = float(series[last_second][:, fz].sum(axis=1).mean())
    weight = robot.total_mass_kg * GRAVITY_M_S2
    torques = series[:, [columns.index(f"jointTorques_{n}_Nm") for n in robot.joint_names]]
    return StandSummary(
        robot=robot.description.name,
        duration_s=duration_s,
        load_kg_per_wrist=load_kg_per_wrist,
        total_mass_kg=robot.total_mass_kg,
        fall=FallFigures.of(run),
        com_drift_m=float(drift.max()),
        foot_force_sum_last_1s_N=foot_load,
        weight_N=weight,
        foot_force_weight_error_pct=100.0 * (foot_load - weight) / weight,
        max_abs_joint_torque_Nm=float(np.abs(torques).max()),
        loop=LoopFigures.of(run, duration_s),
    )
