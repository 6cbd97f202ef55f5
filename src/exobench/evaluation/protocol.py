"""The three-step protocol of METHOD.md Chapter 6, per condition.

1. The robot wears the device and reproduces the motion with the tracker (vector field by
   default); joint angles and torques are recorded.
2. The same world without the device; the servos replay the joint angles measured in step 1.
3. Assist torque = torque without − torque with, per joint, on the common time base
   (`extract_assist`).

The robot needs no model of the device. The simulator's ground truth (the device's generalized
force in step 1) is kept beside the results to measure the extraction's accuracy.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from exobench.control.observed_playback import ObservedPlaybackController
from exobench.control.servo import TrajectoryPlaybackController
from exobench.evaluation.assist_extraction import device_force_at, extract_assist
from exobench.evaluation.condition_facts import ConditionFacts, StripOutcome
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.device_contacts import estimate_device_contacts
from exobench.evaluation.exact_replay import replay_measured_angles
from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_run import lift_scenario
from exobench.experiments.lift_setup import LiftSetup
from exobench.experiments.path_run import PathRunRecording, run_path_scenario
from exobench.experiments.path_state_recorder import CONTROLLER_COLUMNS
from exobench.experiments.posture_strip import start_strip, strip_postures
from exobench.experiments.scenario import Scenario, ScenarioRun
from exobench.experiments.sensor_table import sensor_columns
from exobench.io.run_directory import write_json
from exobench.io.timeseries import write_timeseries_csv


def run_condition(
    config: EvaluationConfig, condition: ConditionConfig, folder: Path, show_progress: bool
) -> ConditionFacts:
    """Run steps 1–3 of one condition and write its tables into ``folder``.

    Files: ``with_device.csv`` and ``without_device.csv`` (sensors, every control period),
    ``assist.csv`` (step 3), ``device_truth.csv`` (the device's generalized force in step 1 at
    the same times), ``device_state.csv`` (its valve, pressure, muscle, hinge and strap state,
    for a device that has one), ``controller.csv``, ``reference.csv`` (``f_trg(x)``, and the
    device's part of it: the field's curve), ``strip.png``; with ``device_contacts``,
    ``device_contacts.json`` and ``device_contacts.csv`` (`estimate_device_contacts`).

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
    # Each run is a separate experiment with its own sensor noise (spawned from the one seed):
    # step 1 is (condition, 1), step 2's replays (condition, 2, replay).
    index = [c.name for c in config.conditions].index(condition.name)
    scenario = replace(lift_scenario(run), noise_stream=(index, 1))
    setup = scenario.plan
    step1 = _step1(scenario, config, f"{condition.name} step 1/2 (with device)", show_progress)
    # The strip's postures are step 1's: it renders in its own process while step 2 runs.
    strip = (
        start_strip(
            step1.run.plant,
            strip_postures(step1.postures, setup.lift_end_x, setup.path),
            folder / "strip.png",
        )
        if config.render
        else None
    )
    try:
        facts = _steps_2_and_3(
            config, condition, run, folder, scenario, step1, index, show_progress
        )
    except BaseException:
        if strip is not None:
            strip.cancel()
        raise
    if strip is not None:
        shot = strip.result()
        facts = replace(
            facts, rendered=StripOutcome(shot.path.name if shot.path else None, shot.reason or None)
        )
    return facts


def _steps_2_and_3(
    config: EvaluationConfig,
    condition: ConditionConfig,
    run: LiftRunConfig,
    folder: Path,
    scenario: Scenario[LiftSetup],
    step1: PathRunRecording,
    index: int,
    show_progress: bool,
) -> ConditionFacts:
    """Step 2 (the replay without the device), step 3 (the subtraction), the tables, the facts."""
    robot, setup = scenario.robot, scenario.plan
    with_device = step1.run.series
    columns = sensor_columns(robot)
    # Step 2: the same world without the device, the servos replaying step 1's encoders until
    # they reach them (`replay_measured_angles`).
    replayed = replay_measured_angles(
        scenario,
        with_device,
        config.replay_corrections,
        f"{condition.name} step 2/2 (replay)",
        show_progress,
        config.replay_correction_cutoff_hz,
        noise_stream=(index, 2),
        inertial_cutoff_hz=config.replay_inertial_cutoff_hz,
    )
    step2 = replayed.run
    errors_deg = np.degrees(replayed.max_error_rad)

    # Step 3, on the common time base of the control periods.
    assist = extract_assist(with_device, step2.series, columns, robot.joint_names)
    _write_tables(folder, setup, step1, step2, assist)
    contacts = None
    if config.device_contacts:
        contacts = estimate_device_contacts(
            scenario.robot, scenario.sim, step1.run, step2, search=config.device_contacts_search
        )
        if "table" in contacts:
            write_timeseries_csv(
                folder / "device_contacts.csv", contacts.pop("columns"), contacts.pop("table")
            )
        write_json(folder / "device_contacts.json", contacts)
    faults = getattr(run.device, "faults", ())
    facts = ConditionFacts(
        step1_fall=_fall(step1.run),
        step2_fall=_fall(step2),
        mujoco_warnings=step1.run.plant.warning_count() + step2.plant.warning_count(),
        wall_time_s=step1.run.timing.wall_s + step2.timing.wall_s,
        simulated_s=2 * run.duration_s,
        lift_end_x=setup.lift_end_x,
        hold_end_x=setup.path.phases[1][2] if len(setup.path.phases) > 1 else None,
        waist_joint=setup.joint,
        controller=run.controller.type,
        load_kg_per_wrist=run.load_kg_per_wrist,
        target_pressure_MPa=getattr(run.device, "target_pressure_MPa", None),
        replay_max_error_deg=float(errors_deg[robot.joint_index(setup.joint)]),
        replay_max_error_deg_by_joint=dict(
            zip(robot.joint_names, errors_deg.tolist(), strict=True)
        ),
        replays=replayed.replays,
        replay_kept=replayed.kept,
        faults=[fault.describe() for fault in faults],
        fault_starts_s=[fault.start_s for fault in faults],
        safety_stop=(
            f"{setup.safety.reason} at t = {setup.safety.held_at_s:.2f} s"
            if setup.safety is not None and setup.safety.held_at_s is not None
            else None
        ),
        device_contacts=contacts,
    )
    return facts


def _step1(
    scenario: Scenario[LiftSetup], config: EvaluationConfig, label: str, show_progress: bool
) -> PathRunRecording:
    """Step 1: the tracker moves the robot, or (``step1: playback``) the servos play the motion.

    A device that supports but does not drive the motion (a passive one) is evaluated on the
    motion played at its sampled timing, the observer running alongside (see
    `ObservedPlaybackController`).
    """
    setup = scenario.plan
    if config.step1 == "playback":
        playback = TrajectoryPlaybackController(
            setup.trajectory,
            scenario.robot.joint_names,
            setup.start.joint_positions,
            start_time_s=config.playback_start_s,
        )
        observed = ObservedPlaybackController(playback, setup.observer, setup.joint_index)
        played = scenario.with_controller(observed)
        return run_path_scenario(played, setup.reference, label=label, show_progress=show_progress)
    return run_path_scenario(scenario, setup.reference, label=label, show_progress=show_progress)


def _write_tables(
    folder: Path,
    setup: LiftSetup,
    step1: PathRunRecording,
    step2: ScenarioRun,
    assist: np.ndarray,
) -> None:
    """The condition's tables (see `run_condition`)."""
    robot = setup.robot
    columns = sensor_columns(robot)
    joint_columns = [f"assist_{n}_Nm" for n in robot.joint_names]
    write_timeseries_csv(folder / "with_device.csv", columns, step1.run.series)
    write_timeseries_csv(folder / "without_device.csv", columns, step2.series)
    write_timeseries_csv(folder / "assist.csv", ["time_s", *joint_columns], assist)
    write_timeseries_csv(folder / "controller.csv", CONTROLLER_COLUMNS, step1.controller_log)
    reference = setup.reference
    # The field's curve is what the device must give: f_trg itself for a relaxed person, less
    # the person's own share otherwise.
    device_part = setup.field.curve_Nm if setup.field is not None else reference.values[:, 0]
    write_timeseries_csv(
        folder / "reference.csv",
        ["x", f"reference_{setup.joint}_Nm", f"device_part_{setup.joint}_Nm"],
        np.column_stack([reference.x_grid, reference.values[:, 0], device_part]),
    )
    # Without a device the log has no rows, and the force is zero.
    truth = step1.run
    force = device_force_at(
        assist[:, 0], truth.device_truth, truth.device_columns, robot.joint_names
    )
    write_timeseries_csv(
        folder / "device_truth.csv",
        ["time_s", *(f"device_tau_{n}_Nm" for n in robot.joint_names)],
        force,
    )
    # The device's own state (valve, pressure, muscles, hinges, straps) at the same times: what
    # a fault does to the device shows there.
    state = [
        i
        for i, name in enumerate(truth.device_columns)
        if i > 0 and not name.startswith(("device_tau_", "device_actuator_tau_"))
    ]
    if state and truth.device_truth.size:
        values = truth.device_truth
        write_timeseries_csv(
            folder / "device_state.csv",
            ["time_s", *(truth.device_columns[i] for i in state)],
            np.column_stack(
                [
                    assist[:, 0],
                    *(np.interp(assist[:, 0], values[:, 0], values[:, i]) for i in state),
                ]
            ),
        )


def _fall(run: ScenarioRun) -> str | None:
    verdict = run.fall()
    return f"{verdict.reason} at t = {verdict.time_s:.2f} s" if verdict.fell else None
