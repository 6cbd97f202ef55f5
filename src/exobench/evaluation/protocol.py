"""The three-step protocol of METHOD.md Chapter 6, per condition.

1. The robot wears the device and reproduces the motion with the tracker (vector field by
   default); joint angles and torques are recorded.
2. The same world without the device; the servos replay the joint angles measured in step 1.
3. Assist torque = torque without − torque with, per joint, on the common time base.

The robot needs no model of the device. The simulator's ground truth (the device's generalized
force in step 1) is kept beside the results to measure the extraction's accuracy.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from exobench.control.servo import TrajectoryPlaybackController
from exobench.devices import build_device
from exobench.devices.base import SimulatedDevice
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.experiments.control_loop import run_control_loop
from exobench.experiments.lift_run import (
    CONTROLLER_COLUMNS,
    LiftRecording,
    LiftRunConfig,
    LiftSetup,
    render_strip,
    simulate_lift,
    strip_postures,
)
from exobench.experiments.sensor_table import sensor_columns
from exobench.io.timeseries import write_timeseries_csv
from exobench.motion.trajectory import JointTrajectory
from exobench.sim.fall_detection import detect_fall
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene


def run_condition(
    config: EvaluationConfig, condition: ConditionConfig, folder: Path, show_progress: bool
) -> dict[str, Any]:
    """Run steps 1–3 of one condition and write its tables into ``folder``.

    Files: ``with_device.csv`` and ``without_device.csv`` (sensors, every control period),
    ``assist.csv`` (step 3), ``device_truth.csv`` (the device's generalized force in step 1 at
    the same times), ``controller.csv``, ``reference.csv`` (``f_trg(x)``), ``strip.png``.

    Args:
        config: The evaluation.
        condition: The condition.
        folder: Where its files go (created).
        show_progress: Show progress bars.

    Returns:
        Facts of the run: falls, warnings, wall times, the snapshot's fate.
    """
    folder.mkdir(parents=True, exist_ok=True)
    run = config.run_config(condition)
    robot = run.robot.load(run.sim.fixed_base, run.load_kg_per_wrist)
    setup = LiftSetup(robot, run)
    device = build_device(robot, run.device) if run.device is not None else None
    label = f"{condition.name} step 1/2 (with device)"
    if config.step1 == "playback":
        record = play_motion(setup, run, device, config.playback_start_s, show_progress, label)
    else:
        record = simulate_lift(setup, run, [device] if device else [], show_progress, label)
    with_device = record.series
    columns = sensor_columns(robot)

    # Step 2: the same world without the device, the servos replaying step 1's encoders.
    angles = [columns.index(f"jointAngles_{n}_rad") for n in robot.joint_names]
    measured = JointTrajectory(with_device[:, 0], robot.joint_names, with_device[:, angles])
    plant = MujocoPlant(build_scene(robot, run.sim), setup.start.q)
    playback = TrajectoryPlaybackController(
        measured, robot.joint_names, setup.start.joint_positions
    )
    playback.reset(0.0)
    steps = with_device.shape[0] - 1
    label = f"{condition.name} step 2/2 (playback)"
    without_device, wall_2 = run_control_loop(plant, playback, steps, label, show_progress)

    # Step 3, on the common time base of the control periods.
    torques = [columns.index(f"jointTorques_{n}_Nm") for n in robot.joint_names]
    assist = without_device[:, torques] - with_device[:, torques]
    times = with_device[:, 0]
    joint_columns = [f"assist_{n}_Nm" for n in robot.joint_names]
    write_timeseries_csv(folder / "with_device.csv", columns, with_device)
    write_timeseries_csv(folder / "without_device.csv", columns, without_device)
    write_timeseries_csv(
        folder / "assist.csv", ["time_s", *joint_columns], np.column_stack([times, assist])
    )
    write_timeseries_csv(folder / "controller.csv", CONTROLLER_COLUMNS, record.controller_log)
    reference = setup.reference
    write_timeseries_csv(
        folder / "reference.csv",
        ["x", f"reference_{setup.joint}_Nm"],
        np.column_stack([reference.x_grid, reference.values[:, 0]]),
    )
    truth_plant = record.plant
    if device is not None:
        truth = truth_plant.device_truth.as_array()
        wanted = [
            truth_plant.device_truth.columns.index(f"device_tau_{n}_Nm") for n in robot.joint_names
        ]
        at_times = np.column_stack([np.interp(times, truth[:, 0], truth[:, c]) for c in wanted])
    else:
        at_times = np.zeros((times.size, robot.n_joints))
    write_timeseries_csv(
        folder / "device_truth.csv",
        ["time_s", *(f"device_tau_{n}_Nm" for n in robot.joint_names)],
        np.column_stack([times, at_times]),
    )
    facts: dict[str, Any] = {
        "step1_fall": _fall(truth_plant),
        "step2_fall": _fall(plant),
        "mujoco_warnings": truth_plant.warning_count() + plant.warning_count(),
        "wall_time_s": record.wall_s + wall_2,
        "simulated_s": 2 * run.duration_s,
        "lift_end_x": setup.lift_end_x,
        "hold_end_x": setup.path.phases[1][2] if len(setup.path.phases) > 1 else None,
        "waist_joint": setup.joint,
        "controller": run.controller.type,
        "load_kg_per_wrist": run.load_kg_per_wrist,
        "target_pressure_MPa": getattr(run.device, "target_pressure_MPa", None),
    }
    if config.render:
        chosen = strip_postures(record.postures, setup.lift_end_x, setup.path)
        shot = render_strip(truth_plant, chosen, folder / "strip.png")
        facts["strip"] = shot.path.name if shot.path else None
        facts["strip_skipped"] = shot.reason or None
    return facts


def play_motion(
    setup: LiftSetup,
    run: LiftRunConfig,
    device: SimulatedDevice | None,
    start_s: float,
    show_progress: bool,
    label: str,
) -> LiftRecording:
    """Step 1 for a device that does not drive the motion: the servos play it while it acts.

    The path parameter is the normalized time of the motion; the observer runs alongside, as it
    would with a tracker, so that its estimate can be compared with the truth.
    """
    robot = setup.robot
    plant = MujocoPlant(build_scene(robot, run.sim, [device] if device else []), setup.start.q)
    playback = TrajectoryPlaybackController(
        setup.trajectory, robot.joint_names, setup.start.joint_positions
    )
    playback.reset(start_s)
    postures: list[tuple[float, float, np.ndarray]] = []
    duration = setup.trajectory.duration_s

    def keep(k: int) -> None:
        if k % 20 == 0:
            t = plant.time_s
            x = min(max((t - start_s) / duration, 0.0), 1.0)
            postures.append((t, x, plant.data.qpos.copy()))

    steps = round(run.duration_s / run.sim.control_period_s)
    series, wall = run_control_loop(plant, playback, steps, label, show_progress, keep)
    columns = sensor_columns(robot)
    tau = series[:, columns.index(f"jointTorques_{setup.joint}_Nm")]
    velocity = series[:, columns.index(f"jointVelocities_{setup.joint}_rad_s")]
    x = np.clip((series[:, 0] - start_s) / duration, 0.0, 1.0)
    observer = setup.observer
    rows = [(series[0, 0], x[0], 0.0, observer.reset(x[0], tau[0], velocity[0]), 0.0)]
    for k in range(1, series.shape[0] - 1):
        estimate = observer.step(float(x[k]), float(tau[k]), float(velocity[k]))
        rate = (x[k] - x[k - 1]) / run.sim.control_period_s
        rows.append((series[k, 0], x[k], rate, estimate, setup.reference.scalar(float(x[k]))[0]))
    return LiftRecording(plant, series, np.array(rows), postures, [], wall)


def _fall(plant: MujocoPlant) -> str | None:
    verdict = detect_fall(plant.truth.as_array())
    return f"{verdict.reason} at t = {verdict.time_s:.2f} s" if verdict.fell else None
