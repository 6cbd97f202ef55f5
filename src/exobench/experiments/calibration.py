"""`exobench calibrate`: the robot on a stand, every joint swept, friction and noise identified.

A short calibration run before the experiments: the robot hangs on a stand (fixed base, so no
contact enters any joint), each joint follows a slow sinusoid of its own frequency about the
standing posture, and `identify_joint_friction` fits each joint's Coulomb and viscous friction,
armature, reading offset and noise from the encoders and torque readings alone. In simulation,
the configured friction, damping, armature, offsets and noise are the truth to check it against
(`calibration.json` has both).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from exobench.control.joint_sweep import JointSweepController
from exobench.estimation.joint_calibration import JointFriction, identify_joint_friction
from exobench.experiments.scenario import FixedPlan, Scenario, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.io.timeseries import write_timeseries_csv
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig

SWEPT_GROUPS = ("right_leg", "left_leg", "waist", "right_arm", "left_arm", "neck")
"""The joint groups the calibration sweeps (the hands' fingers are left alone)."""


class CalibrationConfig(StrictConfig):
    """The calibration run.

    Attributes:
        duration_s: Length of the sweep [s].
        amplitude_rad: Largest sweep amplitude, cut to 40 % of a joint's half range [rad].
        min_frequency_hz: The slowest joint's frequency [Hz].
        max_frequency_hz: The fastest joint's [Hz] (the others spread between).
        robot: The robot.
        sim: The simulated world (its base is fixed to a stand whatever it says).
    """

    duration_s: float = Field(default=24.0, gt=2.0, le=600.0)
    amplitude_rad: float = Field(default=0.25, gt=0.0, le=1.0)
    min_frequency_hz: float = Field(default=0.2, gt=0.0, le=5.0)
    max_frequency_hz: float = Field(default=0.6, gt=0.0, le=5.0)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()


def swept_joints(robot: RobotModel) -> list[str]:
    """The joints the calibration sweeps, in the model's order."""
    groups = robot.description.joint_groups
    names = {j for g in SWEPT_GROUPS if g in groups for j in groups[g]}
    return [n for n in robot.joint_names if n in names]


def calibration_scenario(config: CalibrationConfig) -> tuple[Scenario[FixedPlan], list[str]]:
    """The robot on a stand and the sweep of its joints."""
    sim = config.sim.model_copy(update={"fixed_base": True})

    def plan(robot: RobotModel) -> FixedPlan:
        lo, hi = robot.joint_position_limits()
        standing = np.zeros(robot.n_joints)
        for name, angle in robot.description.standing_joints_rad.items():
            standing[robot.joint_index(name)] = angle
        swept = swept_joints(robot)
        amplitude = np.zeros(robot.n_joints)
        frequency = np.ones(robot.n_joints)
        spread = np.linspace(config.min_frequency_hz, config.max_frequency_hz, len(swept))
        for k, name in enumerate(swept):
            i = robot.joint_index(name)
            amplitude[i] = min(config.amplitude_rad, 0.4 * (hi[i] - lo[i]) / 2.0)
            # Alternate slow and fast so that neighbouring joints never share a frequency.
            frequency[i] = spread[(k * 7) % len(swept)]
        center = np.clip(standing, lo + amplitude, hi - amplitude)
        return FixedPlan(
            robot.configuration(center), JointSweepController(center, amplitude, frequency)
        )

    scenario = Scenario.assemble(config.robot, sim, 0.0, None, config.duration_s, plan)
    return scenario, swept_joints(scenario.robot)


def calibrate(
    config: CalibrationConfig, show_progress: bool = True
) -> tuple[Any, list[JointFriction]]:
    """Run the sweep and identify every swept joint: the sensor table and the joints' figures."""
    scenario, joints = calibration_scenario(config)
    run = run_scenario(scenario, label="calibration sweep", show_progress=show_progress)
    robot = scenario.robot
    columns = sensor_columns(robot)
    series = run.series
    positions = series[:, [columns.index(f"jointAngles_{n}_rad") for n in robot.joint_names]]
    torques = series[:, [columns.index(f"jointTorques_{n}_Nm") for n in robot.joint_names]]
    # What the controller knows: its own (possibly wrong) model of the robot on the stand.
    believed = config.robot.load_believed(True, 0.0)
    found = identify_joint_friction(believed, series[:, 0], positions, torques, joints)
    return run, found


def configured_truth(config: CalibrationConfig, joint: str) -> dict[str, float]:
    """What the simulated world was given at ``joint`` (the identification's truth)."""
    dynamics = config.sim.joints.of(joint)
    return {
        "coulomb_Nm": dynamics.frictionloss_Nm,
        "viscous_Nms_per_rad": dynamics.damping_Nms_per_rad,
        "armature_kgm2": dynamics.armature_kgm2,
        "noise_Nm": config.sim.noise.joint_torque_Nm,
        "offset_spread_Nm": config.sim.torque_sensing.bias_Nm,
    }


def run_calibration(
    config: CalibrationConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Calibrate into the run directory ``out``.

    Writes ``config.yaml``, ``timeseries.csv`` (the sweep's sensors), ``calibration.json`` (per
    joint: identified and configured friction, armature, offset, noise, threshold),
    ``joints.csv`` and ``calibration.png``.

    Returns:
        The content of ``calibration.json``.
    """
    with run_directory(out, overwrite) as folder:
        run, found = calibrate(config, show_progress)
        robot_columns = sensor_columns(run.plant.scene.robot)
        write_resolved_config(folder / "config.yaml", config)
        write_timeseries_csv(folder / "timeseries.csv", robot_columns, run.series)
        joints = {
            f.joint: {**f.as_json(), "configured": configured_truth(config, f.joint)} for f in found
        }
        summary = {
            "duration_s": config.duration_s,
            "joints": joints,
            "fell": run.fall().fell,
        }
        write_json(folder / "calibration.json", summary)
        table = np.array(
            [
                [
                    f.coulomb_Nm,
                    f.viscous_Nms_per_rad,
                    f.armature_kgm2,
                    f.offset_Nm,
                    f.noise_Nm,
                    f.threshold_Nm(),
                ]
                for f in found
            ]
        )
        header = (
            "joint,coulomb_Nm,viscous_Nms_per_rad,armature_kgm2,offset_Nm,noise_Nm,threshold_Nm"
        )
        lines = [header] + [
            ",".join([f.joint, *(f"{v:.6g}" for v in row)])
            for f, row in zip(found, table, strict=True)
        ]
        (folder / "joints.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        _plot(folder / "calibration.png", found, config)
    return summary


def _plot(path: Path, found: list[JointFriction], config: CalibrationConfig) -> None:
    """Identified against configured friction per joint, and each joint's threshold."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [f.joint for f in found]
    x = np.arange(len(names))
    fig, axes = plt.subplots(2, 1, figsize=(12, 6), sharex=True)
    axes[0].bar(x - 0.2, [f.coulomb_Nm for f in found], 0.4, label="Coulomb, identified")
    axes[0].bar(
        x + 0.2,
        [configured_truth(config, n)["coulomb_Nm"] for n in names],
        0.4,
        label="Coulomb, configured",
        alpha=0.6,
    )
    axes[0].set_ylabel("friction [N·m]")
    axes[0].legend(fontsize=8)
    axes[1].bar(x, [f.threshold_Nm() for f in found], 0.6, color="C2", label="contact threshold")
    axes[1].plot(x, [4 * f.noise_Nm for f in found], "k.", label="4 × noise")
    axes[1].set_ylabel("[N·m]")
    axes[1].set_xticks(x, names, rotation=90, fontsize=7)
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title("Joint friction and the contact estimator's thresholds (robot on a stand)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
