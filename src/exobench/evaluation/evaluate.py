"""`exobench evaluate` / `exobench demo`: every condition through the protocol, then the report."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import yaml

from exobench import __version__
from exobench.evaluation.condition_facts import ConditionFacts
from exobench.evaluation.config import EvaluationConfig
from exobench.evaluation.indices import MOMENT_ARM_M, lumbar_indices
from exobench.evaluation.metrics import ConditionTables, condition_metrics
from exobench.evaluation.protocol import run_condition
from exobench.evaluation.report import build_report
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.robot.model import RobotModel

INDICES_LABEL = "Approximations of JIS B 8456-1 and ISO 18646-4 on a humanoid robot"


def condition_robot(config: EvaluationConfig, load_kg: float) -> RobotModel:
    """The robot model of a condition (its loads as point masses)."""
    return config.robot.load(config.sim.fixed_base, load_kg / 2.0)


def analyse(
    folder: Path, config: EvaluationConfig, facts: dict[str, ConditionFacts]
) -> dict[str, Any]:
    """The summary of an evaluation from its condition folders and the facts of the runs."""
    summary: dict[str, Any] = {
        "exobench_version": __version__,
        "robot": None,
        "device": config.device.type,
        "controller": config.controller.type,
        "indices_label": INDICES_LABEL,
        "moment_arm_m": MOMENT_ARM_M,
        "condition_names": [c.name for c in config.conditions],
    }
    verdicts = []
    for condition in config.conditions:
        robot = condition_robot(config, condition.load_kg)
        summary["robot"] = robot.description.name
        tables = ConditionTables.read(folder / "conditions" / condition.name)
        metrics = condition_metrics(robot, tables, facts[condition.name])
        result = {**facts[condition.name].as_json(), **metrics.as_json()}
        result["indices"] = (
            lumbar_indices(robot, tables, metrics.phases_s) if metrics.assist else None
        )
        summary[condition.name] = result
        verdicts.append(f"{condition.name}: {result['verdict']}")
    ok = all(summary[c.name]["verdict"] == "ok" for c in config.conditions)
    summary["verdict"] = "ok" if ok else "; ".join(v for v in verdicts if not v.endswith(": ok"))
    return summary


def write_performance_indicators(folder: Path, summary: dict[str, Any]) -> None:
    """Eurobench-style PI files (YAML ``type: scalar`` / ``vector``) for the headline figures."""
    pi = folder / "pi"
    pi.mkdir(exist_ok=True)
    for name in summary["condition_names"]:
        condition = summary[name]
        if not condition.get("assist"):
            continue
        for joint, values in condition["assist"].items():
            for key in ("mean_Nm", "peak_Nm", "truth_rms_error_pct"):
                if values[key] is None:
                    continue
                document = {"type": "scalar", "value": float(values[key])}
                (pi / f"{name}_{joint}_assist_{key}.yaml").write_text(yaml.safe_dump(document))
        phases = list(condition["per_phase"])
        document = {
            "type": "vector",
            "label": [f"waist assist mean {p} [N·m]" for p in phases],
            "value": [float(condition["per_phase"][p]["waist"]["mean_Nm"]) for p in phases],
        }
        (pi / f"{name}_waist_assist_mean_by_phase.yaml").write_text(yaml.safe_dump(document))


def run_evaluation(
    config: EvaluationConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the protocol for every condition and write the run directory and its report.

    Args:
        config: The evaluation.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show progress bars.

    Returns:
        The summary (also ``summary.json``).
    """
    start = time.perf_counter()
    with run_directory(out, overwrite) as partial:
        write_resolved_config(partial / "config.yaml", config)
        facts = {
            c.name: run_condition(config, c, partial / "conditions" / c.name, show_progress)
            for c in config.conditions
        }
        summary = analyse(partial, config, facts)
        summary["wall_time_s"] = time.perf_counter() - start
        simulated = sum(f.simulated_s for f in facts.values())
        summary["simulated_s"] = simulated
        summary["realtime_factor"] = simulated / summary["wall_time_s"]
        write_json(partial / "summary.json", summary)
        write_performance_indicators(partial, summary)
        build_report(partial, condition_robot(config, config.conditions[0].load_kg))
    return summary


def rebuild_report(folder: Path) -> Path:
    """Rebuild ``report.html`` of an evaluation run directory from its files."""
    from exobench.errors import RunDirectoryError
    from exobench.io.config_file import load_config

    if not (folder / "summary.json").is_file() or not (folder / "config.yaml").is_file():
        raise RunDirectoryError(
            f"{folder} is not an evaluation run directory (no summary.json and config.yaml)",
            hint="give the folder that `exobench evaluate` or `exobench demo` wrote",
        )
    config = load_config(EvaluationConfig, folder / "config.yaml")
    return build_report(folder, condition_robot(config, config.conditions[0].load_kg))
