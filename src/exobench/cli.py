"""The ``exobench`` command.

Every `ExobenchError` becomes one line on stderr, ``exobench: error: <problem> (<fix>)``, and exit
code 2; run directories are written atomically, so a failed command leaves no partial output.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any, NoReturn

from exobench import __version__
from exobench.errors import ConfigError, ExobenchError

EXIT_USAGE = 2

CONDITION_WORKERS_HELP = (
    "processes for the conditions (default: one per core, at most one per condition; 1: none); "
    "the tables do not depend on it"
)


def _overlay(data: dict[str, Any], dotted: str, value: Any) -> None:
    """Set ``data[a][b] = value`` for ``dotted = "a.b"``, creating mappings as needed."""
    keys = dotted.split(".")
    for key in keys[:-1]:
        data = data.setdefault(key, {})
    data[keys[-1]] = value


ROBOT_HELP = (
    "the robot: jvrc1 (default), talos, g1 (pip install 'exobench[robots]'), or a robot "
    "description YAML; replaces the config's"
)


def _apply_robot(config: Any, args: argparse.Namespace) -> Any:
    """``config`` with the robot of ``--robot`` wherever it names one (unchanged without it)."""
    if getattr(args, "robot", None) is None:
        return config
    from exobench.robot.robot_config import robot_choice, with_robot

    robot = robot_choice(args.robot)
    if isinstance(getattr(args, "urdf", None), Path):
        robot = robot.model_copy(update={"urdf": args.urdf.resolve()})
    return with_robot(config, robot)


def _report_run(summary: dict[str, Any], keys: tuple[str, ...], snapshot: bool, out: Path) -> int:
    """Print a run's headline figures, a skipped snapshot's reason and the run directory."""
    print(json.dumps({k: summary.get(k) for k in keys}))
    if summary.get("snapshot") is None and snapshot:
        print(f"snapshot skipped: {summary.get('snapshot_skipped', 'no GL')}", file=sys.stderr)
    print(f"run directory: {out}")
    return 0


def _cmd_robot_info(args: argparse.Namespace) -> int:
    from exobench.robot.bundled_robots import load_robot_description
    from exobench.robot.description import generic_description
    from exobench.robot.info import describe_robot
    from exobench.robot.model import load_robot_model
    from exobench.robot.robot_config import robot_choice

    if sum(x is not None for x in (args.robot, args.description, args.urdf)) > 1:
        raise ConfigError(
            "--robot, --description and --urdf each name the robot", hint="give one of them"
        )
    if args.description is not None:
        description = load_robot_description(args.description)
    elif args.urdf is not None:
        description = generic_description(args.urdf)
    else:
        description = robot_choice(args.robot or "jvrc1").resolve()
    robot = load_robot_model(description, fixed_base=args.fixed_base)
    print(describe_robot(robot))
    return 0


def _cmd_sim_stand(args: argparse.Namespace) -> int:
    from exobench.experiments.stand import StandConfig, run_stand
    from exobench.io.config_file import config_file_data, validate_config
    from exobench.io.run_directory import check_new_run_directory

    data = config_file_data(StandConfig, args.config) if args.config else {}
    for key, value in (
        ("duration_s", args.duration),
        ("load_kg_per_wrist", args.load_kg_per_wrist),
        ("sim.noise.seed", args.seed),
        ("robot.urdf", args.urdf),
    ):
        if value is not None:
            _overlay(data, key, str(value) if isinstance(value, Path) else value)
    if args.no_snapshot:
        data["snapshot"] = False
    config = _apply_robot(validate_config(StandConfig, data, str(args.config or "options")), args)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    summary = run_stand(config, args.out, overwrite=args.overwrite, show_progress=not args.quiet)
    keys = ("fell", "com_drift_m", "mujoco_warnings", "foot_force_weight_error_pct")
    return _report_run(summary.as_json(), keys, config.snapshot, args.out)


def _cmd_sim_hold(args: argparse.Namespace) -> int:
    from exobench.devices.schedule import parse_schedule
    from exobench.experiments.hold import run_hold
    from exobench.experiments.hold_config import HoldConfig
    from exobench.io.config_file import config_file_data, validate_config
    from exobench.io.run_directory import check_new_run_directory

    data = config_file_data(HoldConfig, args.config) if args.config else {}
    if args.device == "none":
        data["device"] = None
    elif args.device is not None:
        given = data.get("device")
        # Keep the file's device settings only when --device names the same type.
        kept = given if isinstance(given, dict) and given.get("type") == args.device else {}
        data["device"] = {**kept, "type": args.device}
    if args.schedule is not None:
        device = data.get("device", {"type": "pneumatic-lumbar"})
        if not isinstance(device, dict) or device.get("type", "pneumatic-lumbar") != (
            "pneumatic-lumbar"
        ):
            raise ConfigError(
                "--schedule switches a valve; only the pneumatic-lumbar device has one",
                hint="drop --schedule or choose --device pneumatic-lumbar",
            )
        schedule = parse_schedule(args.schedule)
        data["device"] = {**device, "schedule": schedule.model_dump(mode="json")}
    for key, value in (
        ("duration_s", args.duration),
        ("load_kg_per_wrist", args.load_kg_per_wrist),
        ("posture.name", args.posture),
        ("sim.noise.seed", args.seed),
    ):
        if value is not None:
            _overlay(data, key, value)
    if args.no_snapshot:
        data["snapshot"] = False
    config = _apply_robot(validate_config(HoldConfig, data, str(args.config or "options")), args)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    summary = run_hold(config, args.out, overwrite=args.overwrite, show_progress=not args.quiet)
    keys = ("fell", "waist_servo_torque_change_Nm", "device_waist_torque_truth_Nm")
    return _report_run(summary.as_json(), keys, config.snapshot, args.out)


def _cmd_run(args: argparse.Namespace) -> int:
    from exobench.experiments.lift_config import LiftRunConfig
    from exobench.experiments.lift_run import run_lift
    from exobench.io.config_file import config_file_data, validate_config
    from exobench.io.run_directory import check_new_run_directory

    data = config_file_data(LiftRunConfig, args.config)
    if args.controller is not None:
        data["controller"] = {"type": args.controller}
    if args.duration is not None:
        data["duration_s"] = args.duration
    if args.no_render:
        data["render"] = False
    config = _apply_robot(validate_config(LiftRunConfig, data, str(args.config)), args)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    summary = run_lift(config, args.out, overwrite=args.overwrite, show_progress=not args.quiet)
    keys = (
        "fell",
        "x_final",
        "x_max",
        "waist_torque_max_during_lift_Nm",
        "waist_torque_peak_without_device_Nm",
        "tracking_rms_deg",
        "observer_rms_error_pct",
    )
    return _report_run(summary.as_json(), keys, config.render, args.out)


def _options_config(model: type[Any], flags: dict[str, str], **values: Any) -> Any:
    """A config built from command-line options; a value it refuses names its option.

    Args:
        model: The config class.
        flags: Each field's option (``{"frame_step": "--frame-step"}``).
        **values: The fields' values.

    Raises:
        ConfigError: Naming the option, its value and why it is refused.
    """
    from pydantic import ValidationError

    try:
        return model(**values)
    except ValidationError as error:
        item = error.errors()[0]
        field = str(item["loc"][0]) if item["loc"] else ""
        flag = flags.get(field, field)
        raise ConfigError(
            f"{flag} {values.get(field)!s}: {item['msg']}", hint=f"see `exobench --help` for {flag}"
        ) from None


def _inputs(args: argparse.Namespace) -> list[Path]:
    """The files a command reads (its config, session, recording, marker map)."""
    names = ("config", "session", "input", "markers", "urdf", "description")
    return [value for name in names if isinstance(value := getattr(args, name, None), Path)]


def _check_workers(workers: int | None) -> None:
    if workers is not None and workers < 1:
        raise ConfigError(f"--workers {workers}: needs at least 1", hint="give --workers 1")


def _evaluate(config: Any, out: Path, args: argparse.Namespace) -> int:
    from exobench.evaluation.evaluate import run_evaluation
    from exobench.io.run_directory import check_new_run_directory

    _check_workers(args.workers)
    check_new_run_directory(out, args.overwrite, _inputs(args))
    summary = run_evaluation(
        config, out, overwrite=args.overwrite, show_progress=not args.quiet, workers=args.workers
    )
    for name, condition in summary.conditions.items():
        waist = (condition.metrics.assist or {}).get("waist")
        line = f"{name}: verdict {condition.verdict}"
        if waist:
            line += (
                f"; waist assist mean {waist.mean_Nm:.1f} N·m, peak {waist.peak_Nm:.1f} N·m, "
                f"error vs truth {waist.truth_rms_error_pct or float('nan'):.2f} % RMS"
            )
        print(line)
        contacts = condition.facts.device_contacts
        if contacts is not None:
            print(f"  device's contacts: {_device_contacts_line(contacts)}")
            if "searched_other_contact_s" in contacts:
                print(f"  device's contacts, links searched: {_searched_line(contacts)}")
            if "observability" in contacts:
                seen = contacts["observability"]["points_searched"]
                print(f"  {_observability_line('points searched', seen)}")
    wall, factor = summary.wall_time_s, summary.realtime_factor
    print(f"wall time {wall:.0f} s (real-time factor {factor:.2f})")
    print(f"report: {out / 'report.html'}")
    return 0


def _device_contacts_line(contacts: dict[str, Any]) -> str:
    """`estimate_device_contacts`'s headline in one line."""
    if "skipped" in contacts:
        return f"skipped ({contacts['skipped']})"
    forces = ", ".join(
        f"{c['link']} {_shown(c['supported_force_error_share'], 100, '%', 1)}"
        for c in contacts["contacts"]
    )
    return (
        f"force off over the supported hold (median) {forces}; another contact found for "
        f"{_shown(contacts['unexpected_contact_s'], 1000, 'ms', 0)}"
    )


def _searched_line(contacts: dict[str, Any]) -> str:
    """The search's links over the supported hold (`searched_contacts`) in one line."""
    links = ", ".join(
        f"{c['link']} found {_shown(c['searched_link_accuracy'], 100, '%', 0)} "
        f"({_shown(c['searched_force_error_share'], 100, '%', 1)} off)"
        for c in contacts["contacts"]
    )
    return (
        f"over the supported hold {links}; a contact elsewhere for "
        f"{_shown(contacts['searched_other_contact_s'], 1000, 'ms', 0)}"
    )


def _cmd_demo(args: argparse.Namespace) -> int:
    from exobench.evaluation.config import EvaluationConfig

    return _evaluate(_apply_robot(EvaluationConfig(), args), args.out, args)


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from exobench.evaluation.config import EvaluationConfig
    from exobench.io.config_file import load_config

    return _evaluate(_apply_robot(load_config(EvaluationConfig, args.config), args), args.out, args)


def _cmd_validate(args: argparse.Namespace) -> int:
    from exobench.evaluation.validation import ValidationConfig, run_validation
    from exobench.evaluation.validation_report import write_validation
    from exobench.io.config_file import load_config
    from exobench.io.run_directory import check_new_run_directory, run_directory

    config = load_config(ValidationConfig, args.config) if args.config else ValidationConfig()
    config = _apply_robot(config, args)
    if args.seeds is not None:
        if not 1 <= args.seeds <= 100:
            raise ConfigError(f"--seeds {args.seeds}: must be 1 to 100", hint="give --seeds 5")
        config = config.model_copy(update={"seeds": args.seeds})
    _check_workers(args.workers)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))

    def say(line: str) -> None:
        if not args.quiet:
            print(line, flush=True)

    runs = config.runs()
    say(f"validating over {len(config.cases)} sensing cases, {len(runs)} evaluations")
    with run_directory(args.out, args.overwrite) as folder:
        rows = run_validation(config, folder, workers=args.workers, progress=say)
        summary = write_validation(folder, config, rows)
    for name, case in summary["cases"].items():
        waist = case["joints"]["waist"]
        rms, peak = waist["rms_error_pct"], waist["peak_error_pct"]
        print(
            f"{name}: waist RMS error {_fmt(rms['mean'])} ± {_fmt(rms['sd'])} % "
            f"(worst {_fmt(rms['max'])} %), peak error worst {_fmt(peak['max'])} %; "
            f"verdict {case['verdict']}"
        )
    print(f"table: {args.out / 'errors.csv'}; figure: {args.out / 'validation.png'}")
    # A validation that ran but missed a bound is a result, not bad input: exit 1, not 2.
    return 0 if summary["verdict"] == "ok" else 1


def _fmt(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from exobench.experiments.calibration import CalibrationConfig, run_calibration
    from exobench.io.config_file import load_config
    from exobench.io.run_directory import check_new_run_directory

    config = load_config(CalibrationConfig, args.config) if args.config else CalibrationConfig()
    config = _apply_robot(config, args)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    summary = run_calibration(
        config, args.out, overwrite=args.overwrite, show_progress=not args.quiet
    )
    joints = summary["joints"]
    worst = max(joints.values(), key=lambda j: j["threshold_Nm"])
    print(
        f"{len(joints)} joints identified; Coulomb friction "
        f"{min(j['coulomb_Nm'] for j in joints.values()):.2f} to "
        f"{max(j['coulomb_Nm'] for j in joints.values()):.2f} N·m, noise "
        f"{max(j['noise_Nm'] for j in joints.values()):.2f} N·m at most; largest contact "
        f"threshold {worst['threshold_Nm']:.2f} N·m ({worst['joint']})"
    )
    print(f"table: {args.out / 'joints.csv'}; figure: {args.out / 'calibration.png'}")
    return 0


def _shown(value: float | None, scale: float, unit: str, digits: int = 1) -> str:
    """A figure scaled to its unit, or ``none``."""
    return "none" if value is None else f"{scale * value:.{digits}f} {unit}"


def _observability_line(hypothesis: str, seen: dict[str, Any]) -> str:
    """What the residual rows tell of the device's contacts (`contact_observability`)."""
    line = (
        f"device's contacts, {hypothesis}: {seen['unknowns']} unknowns, rank {seen['rank']} "
        f"on {seen['loaded_rows']} loaded rows, observable at "
        f"{100 * seen['observable_share']:.0f} % of the supported hold's readings"
    )
    for blind in seen["unobservable"]:
        line += "; blind to " + " ".join(f"{v:+.2f} {name}" for name, v in blind.items())
    return line


def _cmd_contact(args: argparse.Namespace) -> int:
    from exobench.experiments.contact_run import ContactScenarioConfig, run_contact
    from exobench.io.config_file import load_config
    from exobench.io.run_directory import check_new_run_directory

    config = (
        load_config(ContactScenarioConfig, args.config) if args.config else ContactScenarioConfig()
    )
    config = _apply_robot(config, args)
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    summary = run_contact(config, args.out, overwrite=args.overwrite, show_progress=not args.quiet)

    print(
        f"detected after {_shown(summary['detection_latency_s'], 1000, 'ms')}, "
        f"false detections {_shown(summary['false_positive_s'], 1000, 'ms')}"
    )
    for contact in summary["contacts"]:
        print(
            f"{contact['probe']} on {contact['truth_link']}: force error "
            f"{_shown(contact['force_error_N'], 1, 'N')} (median), link right "
            f"{_shown(contact['link_accuracy'], 100, '%', 0)} of the contact time, "
            + (
                "point declared (the device's anchors)"
                if contact.get("point_declared")
                else f"point error {_shown(contact['point_error_median_m'], 1000, 'mm')} (median)"
            )
        )
        if "supported_hold_s" in contact:
            print(
                f"  over the device's supported hold ({contact['supported_hold_s']:.2f} s): "
                f"link right {_shown(contact['supported_link_accuracy'], 100, '%', 0)}, force "
                f"{_shown(contact['supported_force_error_share'], 100, '%', 0)} off (median)"
            )
    seen = summary.get("device_observability")
    if seen is not None:
        print(_observability_line("anchors declared", seen["declared"]))
        print(_observability_line("points searched", seen["points_searched"]))
    rendered = ", render.png" if summary.get("render", {}).get("snapshot") else ""
    print(f"summary: {args.out / 'summary.json'}; figures: force.png, where.png{rendered}")
    return 0


def _cmd_contact_sweep(args: argparse.Namespace) -> int:
    from exobench.experiments.contact_sweep import ContactSweepConfig, run_contact_sweep
    from exobench.io.config_file import load_config
    from exobench.io.run_directory import check_new_run_directory

    config = load_config(ContactSweepConfig, args.config) if args.config else ContactSweepConfig()
    config = _apply_robot(config, args)
    if args.count is not None:
        if not 1 <= args.count <= 10000:
            raise ConfigError(f"--count {args.count}: must be 1 to 10000", hint="give --count 50")
        config = config.model_copy(update={"count": args.count})
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    s = run_contact_sweep(config, args.out, overwrite=args.overwrite, show_progress=not args.quiet)

    print(
        f"{s['count']} contacts ({s['fell']} fell): link right "
        f"{_shown(s['link_accuracy'], 100, '%', 0)} of the contact time, "
        f"point error {_shown(s['point_error_median_m'], 1000, 'mm')} and force error "
        f"{_shown(s['force_error_median_N'], 1, 'N')} (medians), detected after "
        f"{_shown(s['detection_latency_median_s'], 1000, 'ms')}"
    )
    print(f"summary: {args.out / 'summary.json'}; table: {args.out / 'contacts.csv'}")
    return 0


def _cmd_campaign(args: argparse.Namespace) -> int:
    from exobench.campaign.config import CampaignConfig
    from exobench.campaign.run_campaign import run_campaign
    from exobench.io.config_file import load_config

    _check_workers(args.workers)
    if args.workers is not None and (args.address or os.environ.get("RAY_ADDRESS")):
        raise ConfigError(
            "--workers sets the CPUs of a local Ray instance; a cluster (--address or "
            "RAY_ADDRESS) offers its own",
            hint="leave --workers out, or run without --address",
        )
    config = _apply_robot(load_config(CampaignConfig, args.config), args)
    try:
        summary = run_campaign(
            config,
            args.out,
            source_folder=args.config.parent,
            address=args.address,
            workers=args.workers,
            retry_failed=args.retry_failed,
            overwrite=args.overwrite,
            show_progress=not args.quiet,
            say=None if args.quiet else _say,
        )
    except (KeyboardInterrupt, Terminated) as stop:
        what = "interrupted" if isinstance(stop, KeyboardInterrupt) else "terminated"
        print(
            f"exobench: {what}; the finished points are kept in {args.out}: the same command "
            "resumes where it stopped",
            file=sys.stderr,
        )
        return 130 if isinstance(stop, KeyboardInterrupt) else 143
    print(
        f"{summary['finished']} of {summary['points']} points finished, {summary['failed']} "
        f"failed, {summary['ok_points']} with verdict ok"
    )
    rate = summary["this_run"]["points_per_hour"]
    if rate is not None:
        print(f"this run: {summary['this_run']['points_run']} points, {rate:.0f} points/hour")
    print(f"results: {args.out / 'results.parquet'}")
    print(f"report: {args.out / 'report.html'}")
    return 0 if summary["failed"] == 0 else 1


def _cmd_report(args: argparse.Namespace) -> int:
    from exobench.evaluation.evaluate import rebuild_report

    print(f"report: {rebuild_report(args.folder)}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from exobench.bench import run_bench
    from exobench.io.run_directory import write_json

    if args.out.parent and not args.out.parent.exists():
        raise ExobenchError(f"folder {args.out.parent} does not exist", hint="create it first")
    if not args.out.parent.is_dir():
        raise ExobenchError(
            f"cannot write {args.out}: {args.out.parent} is not a folder",
            hint="give --out a JSON file's path in a folder",
        )
    if not os.access(args.out.parent, os.W_OK | os.X_OK):
        raise ExobenchError(
            f"cannot write {args.out}: {args.out.parent} is not writable",
            hint="give --out a path in a folder you can write to",
        )
    if args.out.is_dir():
        # Found before minutes of measuring, not after.
        raise ExobenchError(f"{args.out} is a folder", hint="give --out a JSON file's path")
    results = run_bench()
    tmp = args.out.with_name(f".{args.out.name}.partial")
    write_json(tmp, results)
    tmp.replace(args.out)
    print(json.dumps(results, indent=2))
    return 0


def _cmd_config_schema(args: argparse.Namespace) -> int:
    from exobench.campaign.config import CampaignConfig
    from exobench.evaluation.config import EvaluationConfig
    from exobench.evaluation.validation import ValidationConfig
    from exobench.experiments.calibration import CalibrationConfig
    from exobench.experiments.contact_run import ContactScenarioConfig
    from exobench.experiments.contact_sweep import ContactSweepConfig
    from exobench.experiments.hold_config import HoldConfig
    from exobench.experiments.lift_config import LiftRunConfig
    from exobench.experiments.stand import StandConfig
    from exobench.io.config_file import StrictConfig

    schemas: dict[str, type[StrictConfig]] = {
        "stand": StandConfig,
        "hold": HoldConfig,
        "run": LiftRunConfig,
        "evaluate": EvaluationConfig,
        "validate": ValidationConfig,
        "calibrate": CalibrationConfig,
        "contact": ContactScenarioConfig,
        "contact-sweep": ContactSweepConfig,
        "campaign": CampaignConfig,
    }
    print(json.dumps(schemas[args.experiment].model_json_schema(), indent=2))
    return 0


def _cmd_human_synth(args: argparse.Namespace) -> int:
    from exobench.human.synthetic import write_synthetic_session
    from exobench.io.run_directory import run_directory

    with run_directory(args.out, args.overwrite) as folder:
        write_synthetic_session(folder, progress=None if args.quiet else _say)
    print(f"session: {args.out / 'session.yaml'}")
    return 0


def _say(line: str) -> None:
    print(f"  {line}", file=sys.stderr)


def _cmd_human_analyze(args: argparse.Namespace) -> int:
    from exobench.human.analysis import analyze_session
    from exobench.human.outputs import write_analysis
    from exobench.human.session import load_session
    from exobench.io.run_directory import check_new_run_directory, run_directory

    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    session = load_session(args.session)
    analysis = analyze_session(session, args.session.parent, None if args.quiet else _say)
    with run_directory(args.out, args.overwrite) as folder:
        saved = write_analysis(folder, analysis)
    keys = ("gains", "gains_truth", "fit_r2", "own_torque_rms_error_pct", "assumption2_holds")
    print(json.dumps({k: saved.get(k) for k in keys}))
    for load, group in saved["per_load"].items():
        print(f"{load}: ratio {group['ratio_mean']:.4f} ± {group['ratio_sd']:.4f}")
    print(saved["assumption2_verdict"])
    print(f"run directory: {args.out}")
    return 0


def _cmd_chain(args: argparse.Namespace) -> int:
    from exobench.evaluation.person_to_robot import PersonToRobotConfig, run_person_to_robot
    from exobench.io.run_directory import check_new_run_directory

    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    config = _options_config(
        PersonToRobotConfig,
        {"trial": "--trial", "target_pressure_MPa": "--pressure-MPa", "duration_s": "--duration-s"},
        trial=args.trial,
        target_pressure_MPa=args.pressure_MPa,
        duration_s=args.duration_s,
    )
    config = _apply_robot(config, args)
    summary = run_person_to_robot(
        args.out,
        args.session,
        config,
        overwrite=args.overwrite,
        progress=None if args.quiet else _say,
    )
    print(json.dumps({k: summary[k] for k in ("human", "retarget", "robot")}))
    print(f"verdict: {summary['verdict']}")
    print(f"figure: {args.out / 'person_and_robot.png'}")
    print(f"robot report: {args.out / 'robot' / 'report.html'}")
    return 0


def _cmd_retarget(args: argparse.Namespace) -> int:

    from exobench.io.run_directory import check_new_run_directory, run_directory
    from exobench.retarget.outputs import write_retarget
    from exobench.retarget.recording import file_recording, session_recording
    from exobench.retarget.retargeting import RetargetConfig
    from exobench.retarget.trial_retargeting import retarget_recording
    from exobench.robot.robot_config import RobotConfig, robot_choice

    if args.input.suffix.lower() in (".yaml", ".yml"):
        if args.trial is None:
            raise ConfigError(
                f"{args.input} is a session: say which trial", hint="add --trial NAME"
            )
        recording = session_recording(args.input, args.trial)
    else:
        if args.trial is not None:
            raise ConfigError("--trial is for a session.yaml", hint="drop --trial for a recording")
        recording = file_recording(
            args.input, device=args.device, person_mass_kg=args.person_mass_kg
        )
    if args.load_kg is not None:
        recording = replace(recording, load_kg=args.load_kg)
    config = _options_config(
        RetargetConfig,
        {"marker_map": "--markers", "frame_step": "--frame-step", "up_axis": "--up-axis"},
        marker_map=args.markers,
        frame_step=args.frame_step,
        up_axis=args.up_axis,
    )
    check_new_run_directory(args.out, args.overwrite, _inputs(args))
    robot = robot_choice(args.robot) if args.robot is not None else RobotConfig()
    done = retarget_recording(
        recording,
        robot.load(False, 0.0),
        config,
        device=args.device,
        input_name=str(args.input),
        progress=None if args.quiet else _say,
    )
    with run_directory(args.out, args.overwrite) as folder:
        summary = write_retarget(folder, done.result, done.robot, done.source)
    keys = ("frames", "marker_rms_m", "com_margin_min_m", "zmp_margin_min_m", "time_scale")
    print(json.dumps({k: summary[k] for k in keys}))
    print(f"verdict: {summary['verdict']}")
    print(f"run directory: {args.out}")
    return 0


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, as every other error of the command."""

    def error(self, message: str) -> NoReturn:
        print(f"exobench: error: {message} (see `{self.prog} --help`)", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """Print a warning as one line, ``exobench: warning: ...``, not as a source excerpt."""
    text = " ".join(str(message).split())
    print(f"exobench: warning: {text}", file=sys.stderr)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``exobench`` command."""
    parser = _OneLineParser(
        prog="exobench",
        description="Measure what a wearable assistive device does, on a humanoid robot "
        "that reproduces human motion (simulated: MuJoCo + JVRC-1).",
    )
    parser.add_argument("--version", action="version", version=f"exobench {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True

    robot = commands.add_parser("robot", help="inspect the robot model")
    robot_commands = robot.add_subparsers(dest="robot_command", metavar="COMMAND")
    robot_commands.required = True
    info = robot_commands.add_parser(
        "info", help="print joints, limits, masses, frames and sensors of a robot"
    )
    info.add_argument(
        "--robot", help="a bundled robot: jvrc1 (default), talos or g1, or a description YAML"
    )
    info.add_argument("--urdf", type=Path, help="a bare URDF (no groups, frames or soles)")
    info.add_argument(
        "--description", type=Path, help="a YAML robot description (groups, frames, soles)"
    )
    info.add_argument("--fixed-base", action="store_true", help="load with a fixed base")
    info.set_defaults(handler=_cmd_robot_info)

    sim = commands.add_parser("sim", help="run the simulated robot")
    sim_commands = sim.add_subparsers(dest="sim_command", metavar="COMMAND")
    sim_commands.required = True
    stand = sim_commands.add_parser(
        "stand",
        help="hold the standing posture (knees slightly bent) and write a run directory",
        description="Hold the standing posture and write a run directory: config.yaml, "
        "timeseries.csv, truth.csv, summary.json, stand.png and snapshot.png.",
    )
    stand.add_argument("--config", type=Path, help="a YAML stand config (see config-schema)")
    stand.add_argument("--duration", type=float, help="simulated time [s] (default 10)")
    stand.add_argument("--load-kg-per-wrist", type=float, help="mass held at each wrist [kg]")
    stand.add_argument("--seed", type=int, help="sensor noise seed")
    stand.add_argument("--robot", help=ROBOT_HELP)
    stand.add_argument("--urdf", type=Path, help="another URDF with the robot's joint names")
    stand.add_argument("--no-snapshot", action="store_true", help="skip the rendered PNG")
    stand.add_argument("--out", type=Path, required=True, help="run directory to create")
    stand.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    stand.add_argument("--quiet", action="store_true", help="no progress bar")
    stand.set_defaults(handler=_cmd_sim_stand)

    hold = sim_commands.add_parser(
        "hold",
        help="hold a posture wearing a device switched on and off; write a run directory",
        description="Hold a posture (bent by default) while wearing a device whose valve "
        "follows a schedule unknown to the controller. Writes config.yaml, timeseries.csv, "
        "truth.csv, device_truth.csv, summary.json, hold.png and snapshot.png.",
    )
    hold.add_argument("--config", type=Path, help="a YAML hold config (see config-schema hold)")
    hold.add_argument("--posture", choices=["bent", "stand"], help="posture to hold")
    hold.add_argument(
        "--device",
        help="device type: pneumatic-lumbar (default), passive-elastic, ideal-torque or none",
    )
    hold.add_argument("--schedule", help="valve schedule, e.g. on=2,off=8 (times in s)")
    hold.add_argument("--duration", type=float, help="simulated time [s] (default 14)")
    hold.add_argument("--load-kg-per-wrist", type=float, help="mass held at each wrist [kg]")
    hold.add_argument("--seed", type=int, help="sensor noise seed")
    hold.add_argument("--no-snapshot", action="store_true", help="skip the rendered PNG")
    hold.add_argument("--robot", help=ROBOT_HELP)
    hold.add_argument("--out", type=Path, required=True, help="run directory to create")
    hold.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    hold.add_argument("--quiet", action="store_true", help="no progress bar")
    hold.set_defaults(handler=_cmd_sim_hold)

    run = commands.add_parser(
        "run",
        help="reproduce the lift wearing a device with a tracker; write a run directory",
        description="Run one scenario (robot, loads, device and schedule, motion, controller) "
        "from a YAML config (see config-schema run and examples/). Writes config.yaml, "
        "timeseries.csv, controller.csv, truth.csv, device_truth.csv, motion.csv, summary.json, "
        "run.png, xtau.png and strip.png.",
    )
    run.add_argument("config", type=Path, help="the scenario (YAML)")
    run.add_argument(
        "--controller", choices=["vector-field", "torque-tracking"], help="override the tracker"
    )
    run.add_argument("--duration", type=float, help="simulated time [s]")
    run.add_argument("--no-render", action="store_true", help="skip the rendered posture strip")
    run.add_argument("--robot", help=ROBOT_HELP)
    run.add_argument("--out", type=Path, required=True, help="run directory to create")
    run.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.set_defaults(handler=_cmd_run)

    demo = commands.add_parser(
        "demo",
        help="the default evaluation: JVRC-1 wearing the pneumatic device, 4 kg and 6 kg",
        description="Evaluate the bundled pneumatic lumbar device on JVRC-1 with 4 kg and 6 kg "
        "(Chapter 6 protocol) and write an HTML report with its data.",
    )
    demo.add_argument("--robot", help=ROBOT_HELP)
    demo.add_argument("--out", type=Path, default=Path("runs/demo"), help="run directory")
    demo.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    demo.add_argument("--quiet", action="store_true", help="no progress bars")
    demo.add_argument("--workers", type=int, help=CONDITION_WORKERS_HELP)
    demo.set_defaults(handler=_cmd_demo)

    evaluate = commands.add_parser(
        "evaluate", help="evaluate a device from a YAML config (see config-schema evaluate)"
    )
    evaluate.add_argument("config", type=Path, help="the evaluation (YAML)")
    evaluate.add_argument("--robot", help=ROBOT_HELP)
    evaluate.add_argument("--out", type=Path, required=True, help="run directory to create")
    evaluate.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    evaluate.add_argument("--quiet", action="store_true", help="no progress bars")
    evaluate.add_argument("--workers", type=int, help=CONDITION_WORKERS_HELP)
    evaluate.set_defaults(handler=_cmd_evaluate)

    validate = commands.add_parser(
        "validate",
        help="the demo's evaluation under a matrix of sensing conditions, errors vs the truth",
        description="Run the evaluation (the demo's, or the config's) under sensing conditions "
        "(torque noise, joint friction, model error, HRP-4-like sensing), several seeds each, "
        "and tabulate the waist's and hips' extraction errors against the simulator's truth. "
        "Writes runs/ (one evaluation run directory per run), errors.csv, summary.json and "
        "validation.png.",
    )
    validate.add_argument(
        "--config", type=Path, help="a YAML validation matrix (see config-schema validate)"
    )
    validate.add_argument("--seeds", type=int, help="seeds per random case (default 5)")
    validate.add_argument(
        "--workers", type=int, help="worker processes (default: one per core; 1: none)"
    )
    validate.add_argument("--robot", help=ROBOT_HELP)
    validate.add_argument("--out", type=Path, required=True, help="run directory to create")
    validate.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    validate.add_argument("--quiet", action="store_true", help="no progress lines")
    validate.set_defaults(handler=_cmd_validate)

    calibrate = commands.add_parser(
        "calibrate",
        help="the robot on a stand, every joint swept: friction, armature, offsets, noise",
        description="Hang the robot on a stand, sweep every joint (legs, waist, arms, neck) "
        "with slow sinusoids and identify each joint's Coulomb and viscous friction, armature, "
        "torque-reading offset and noise from its encoders and torque readings, and the "
        "threshold a contact must exceed there. Writes config.yaml, timeseries.csv, "
        "calibration.json, joints.csv and calibration.png.",
    )
    calibrate.add_argument(
        "--config", type=Path, help="a YAML calibration (see config-schema calibrate)"
    )
    calibrate.add_argument("--robot", help=ROBOT_HELP)
    calibrate.add_argument("--out", type=Path, required=True, help="run directory to create")
    calibrate.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    calibrate.add_argument("--quiet", action="store_true", help="no progress bar")
    calibrate.set_defaults(handler=_cmd_calibrate)

    contact = commands.add_parser(
        "contact",
        help="probes or a worn device touch the robot; detect, measure and locate them",
        description="Run the robot untouched (the contact-free run the per-joint thresholds "
        "come from), then with probes pushing or pulling its links (or a device worn), "
        "standing, lifting or holding the bent posture; the contact estimator (momentum "
        "observer, link search, line of action, point on the mesh; several contacts apart "
        "with estimator.max_contacts) runs on every reading and is compared with the truth. "
        "Writes config.yaml, contact.csv, thresholds.csv, summary.json, force.png, where.png "
        "and render.png.",
    )
    contact.add_argument(
        "config", type=Path, nargs="?", help="a YAML contact scenario (see config-schema contact)"
    )
    contact.add_argument("--robot", help=ROBOT_HELP)
    contact.add_argument("--out", type=Path, required=True, help="run directory to create")
    contact.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    contact.add_argument("--quiet", action="store_true", help="no progress bar")
    contact.set_defaults(handler=_cmd_contact)

    sweep = commands.add_parser(
        "contact-sweep",
        help="seeded random pushes over the robot's links, each detected, measured and located",
        description="Push random points of random links of the robot (5-60 N within 30 "
        "degrees of the surface's normal, from a seed), one at a time or contacts_at_once on "
        "different limbs, standing or during the lift (scenario.motion), and compare the "
        "contact estimator with each push's truth. Writes config.yaml, contacts.csv and "
        "summary.json.",
    )
    sweep.add_argument(
        "config", type=Path, nargs="?", help="a YAML sweep (see config-schema contact-sweep)"
    )
    sweep.add_argument("--count", type=int, help="how many contacts (overrides the config)")
    sweep.add_argument("--robot", help=ROBOT_HELP)
    sweep.add_argument("--out", type=Path, required=True, help="run directory to create")
    sweep.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    sweep.add_argument("--quiet", action="store_true", help="no progress bar")
    sweep.set_defaults(handler=_cmd_contact_sweep)

    human = commands.add_parser("human", help="Chapter 2: mocap and EMG of a person lifting")
    human_commands = human.add_subparsers(dest="human_command", metavar="COMMAND")
    human_commands.required = True
    synth = human_commands.add_parser(
        "synth", help="write a synthetic session (known truth): squat/stoop, 5/10 kg, ±device"
    )
    synth.add_argument("--out", type=Path, required=True, help="session folder to create")
    synth.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    synth.add_argument("--quiet", action="store_true", help="no progress lines")
    synth.set_defaults(handler=_cmd_human_synth)
    analyze = human_commands.add_parser(
        "analyze", help="lumbar moment, EMG gains and the user's own torque of a session"
    )
    analyze.add_argument("session", type=Path, help="the session's session.yaml")
    analyze.add_argument("--out", type=Path, required=True, help="run directory to create")
    analyze.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    analyze.add_argument("--quiet", action="store_true", help="no progress lines")
    analyze.set_defaults(handler=_cmd_human_analyze)

    retarget = commands.add_parser(
        "retarget",
        help="put a person's marker recording on the robot (morphing, balance, limits)",
        description="Retarget a human trial to the robot: the morphing (segment scales, marker "
        "offsets) identified with the motion, then made feasible on the robot carrying the "
        "load and the device (planted soles, CoM and ZMP margins, limits, no self-collision). "
        "Writes trajectory.csv, summary.json, person_and_robot.png and balance.png.",
    )
    retarget.add_argument("input", type=Path, help="a session.yaml (with --trial) or a C3D/TRC")
    retarget.add_argument("--trial", help="the session's trial to retarget")
    retarget.add_argument("--markers", type=Path, help="a YAML marker map (docs/retarget.md)")
    retarget.add_argument("--load-kg", type=float, help="the load the person held [kg]")
    retarget.add_argument("--person-mass-kg", type=float, help="the person's mass [kg]")
    retarget.add_argument("--device", action="store_true", help="the robot wears the device")
    retarget.add_argument("--frame-step", type=int, default=1, help="use every n-th frame")
    retarget.add_argument(
        "--up-axis",
        default="z",
        choices=["x", "y", "z", "-x", "-y", "-z"],
        help="the recording's vertical axis (y for OpenSim-style TRC files)",
    )
    retarget.add_argument("--robot", help=ROBOT_HELP)
    retarget.add_argument("--out", type=Path, required=True, help="run directory to create")
    retarget.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    retarget.add_argument("--quiet", action="store_true", help="no progress lines")
    retarget.set_defaults(handler=_cmd_retarget)

    chain = commands.add_parser(
        "chain",
        help="the whole chain: a person's lift analysed, retargeted, evaluated on the robot",
        description="A person's lifting trial with the device (the synthetic subject's unless "
        "--session names a session), analysed on the human side (lumbar moment, own torque, "
        "the device's share), retargeted to the robot with its load and the device, and "
        "evaluated on the robot wearing the simulated device with the person's own share "
        "given by the robot's waist. Writes person/, human/, retarget/, robot/ (an evaluation "
        "run directory with its report), person_and_robot.png and summary.json.",
    )
    chain.add_argument("--session", type=Path, help="a session.yaml (default: synthetic)")
    chain.add_argument("--trial", default="stoop_5kg_device", help="the trial (with the device)")
    chain.add_argument("--pressure-MPa", type=float, default=0.5, help="the device's pressure")
    chain.add_argument("--duration-s", type=float, default=28.0, help="length of each step [s]")
    chain.add_argument("--robot", help=ROBOT_HELP)
    chain.add_argument("--out", type=Path, required=True, help="run directory to create")
    chain.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    chain.add_argument("--quiet", action="store_true", help="no progress lines")
    chain.set_defaults(handler=_cmd_chain)

    campaign = commands.add_parser(
        "campaign",
        help="many evaluations over a grid or list of settings, on Ray; resumable",
        description="Run every point of a campaign (a base evaluation varied along axes: see "
        "config-schema campaign and examples/campaign_devices.yaml) as a Ray task: a local "
        "instance on this machine's cores, or the cluster at --address / RAY_ADDRESS. Each "
        "point is an evaluation run directory under OUT/points/<id>/; a stopped campaign "
        "resumes with the same command. Writes results.parquet, results.csv, "
        "campaign_summary.json and report.html. Exit code 1 if a point failed.",
    )
    campaign.add_argument("config", type=Path, help="the campaign (YAML)")
    campaign.add_argument("--robot", help=ROBOT_HELP)
    campaign.add_argument("--out", type=Path, required=True, help="the campaign's folder")
    campaign.add_argument(
        "--address", help="a Ray cluster to run on (host:port or auto; default RAY_ADDRESS)"
    )
    campaign.add_argument(
        "--workers", type=int, help="CPUs of the local Ray instance (default: every core)"
    )
    campaign.add_argument(
        "--retry-failed", action="store_true", help="run the points that failed before again"
    )
    campaign.add_argument(
        "--overwrite", action="store_true", help="replace OUT if it holds another campaign"
    )
    campaign.add_argument("--quiet", action="store_true", help="no progress bar")
    campaign.set_defaults(handler=_cmd_campaign)

    report = commands.add_parser("report", help="rebuild the HTML report of an evaluation")
    report.add_argument("folder", type=Path, help="the evaluation's run directory")
    report.set_defaults(handler=_cmd_report)

    bench = commands.add_parser("bench", help="measure simulator, model and loop speed; save JSON")
    bench.add_argument("--out", type=Path, required=True, help="JSON file to write")
    bench.set_defaults(handler=_cmd_bench)

    schema = commands.add_parser("config-schema", help="print the JSON schema of a config")
    schema.add_argument(
        "experiment",
        nargs="?",
        default="stand",
        choices=[
            "stand",
            "hold",
            "run",
            "evaluate",
            "validate",
            "calibrate",
            "contact",
            "contact-sweep",
            "campaign",
        ],
    )
    schema.set_defaults(handler=_cmd_config_schema)
    return parser


class Terminated(BaseException):
    """SIGTERM, raised where the process is so that partial outputs are cleaned up as on Ctrl-C."""


def _terminate(signum: int, frame: Any) -> None:
    raise Terminated()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    args = build_parser().parse_args(argv)
    handler: Callable[[argparse.Namespace], int] = args.handler
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            return handler(args)
    except ExobenchError as error:
        print(f"exobench: error: {error.one_line()}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("exobench: interrupted; no partial output was kept", file=sys.stderr)
        return 130
    except Terminated:
        print("exobench: terminated; no partial output was kept", file=sys.stderr)
        return 143
    except BrokenPipeError:
        # Whoever read the output stopped reading (`exobench config-schema | head`): nothing
        # to report; stdout goes to /dev/null so that closing it at exit does not fail again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
