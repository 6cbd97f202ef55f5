"""`exobench evaluate` / `exobench demo`: every condition through the protocol, then the report."""

from __future__ import annotations

import concurrent.futures
import os
import sys
import time
from pathlib import Path

import yaml

from exobench import __version__
from exobench.errors import SimulationError
from exobench.evaluation.condition_facts import ConditionFacts
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluation_summary import ConditionResult, EvaluationSummary
from exobench.evaluation.indices import MOMENT_ARM_M, lumbar_indices
from exobench.evaluation.metrics import ConditionTables, condition_metrics
from exobench.evaluation.process_pool import spawn_pool, stop_workers
from exobench.evaluation.protocol import run_condition
from exobench.evaluation.report import build_report
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.robot.model import RobotModel

INDICES_LABEL = "Approximations of JIS B 8456-1 and ISO 18646-4 on a humanoid robot"


def condition_robot(config: EvaluationConfig, load_kg: float) -> RobotModel:
    """The robot model of a condition (its loads as point masses)."""
    return config.robot.load(config.sim.fixed_base, load_kg / 2.0)


def analyse_condition(
    config: EvaluationConfig, condition: ConditionConfig, folder: Path, facts: ConditionFacts
) -> ConditionResult:
    """Step 3's figures of one condition, from the tables of its ``folder`` as written."""
    robot = condition_robot(config, condition.load_kg)
    tables = ConditionTables.read(folder)
    metrics = condition_metrics(robot, tables, facts)
    indices = lumbar_indices(robot, tables, metrics.phases_s) if metrics.assist else None
    return ConditionResult(facts, metrics, indices)


def run_and_analyse_condition(
    config: EvaluationConfig, condition: ConditionConfig, folder: Path, show_progress: bool
) -> ConditionResult:
    """`run_condition`, then `analyse_condition` on the tables it wrote, in one process.

    A worker analyses its own condition: the figures come from the files, as
    ``exobench report`` reads them, and the conditions' analyses run side by side instead of
    one after the other once all have run (1 s of the demo's 13).
    """
    facts = run_condition(config, condition, folder, show_progress)
    return analyse_condition(config, condition, folder, facts)


def summarise(config: EvaluationConfig, results: dict[str, ConditionResult]) -> EvaluationSummary:
    """The summary of an evaluation from its conditions' results (in the config's order)."""
    return EvaluationSummary(
        exobench_version=__version__,
        robot=config.robot.resolve().name,
        device=config.device.type,
        controller=config.controller.type,
        indices_label=INDICES_LABEL,
        moment_arm_m=MOMENT_ARM_M,
        conditions={c.name: results[c.name] for c in config.conditions},
    )


def write_performance_indicators(folder: Path, summary: EvaluationSummary) -> None:
    """Eurobench-style PI files (YAML ``type: scalar`` / ``vector``) for the headline figures."""
    pi = folder / "pi"
    pi.mkdir(exist_ok=True)
    for name, condition in summary.conditions.items():
        assist, per_phase = condition.metrics.assist, condition.metrics.per_phase
        if not assist or per_phase is None:
            continue
        for joint, statistics in assist.items():
            for key in ("mean_Nm", "peak_Nm", "truth_rms_error_pct"):
                value = getattr(statistics, key)
                if value is None:
                    continue
                document = {"type": "scalar", "value": float(value)}
                (pi / f"{name}_{joint}_assist_{key}.yaml").write_text(yaml.safe_dump(document))
        document = {
            "type": "vector",
            "label": [f"waist assist mean {p} [N·m]" for p in per_phase],
            "value": [float(per_phase[p]["waist"].mean_Nm) for p in per_phase],
        }
        (pi / f"{name}_waist_assist_mean_by_phase.yaml").write_text(yaml.safe_dump(document))


def condition_workers(config: EvaluationConfig, workers: int | None) -> int:
    """How many processes run an evaluation's conditions.

    Args:
        config: The evaluation.
        workers: Asked for (None: one per core, at most one per condition; 1: this process).
    """
    return max(1, min(workers or os.cpu_count() or 1, len(config.conditions)))


def run_conditions(
    config: EvaluationConfig,
    folder: Path,
    *,
    workers: int | None = None,
    show_progress: bool = True,
) -> dict[str, ConditionResult]:
    """Run and analyse every condition into ``folder/conditions``, in parallel where cores allow.

    The conditions are independent experiments (own loads, own noise streams spawned from the
    one seed), so running them in separate processes gives the tables of the sequential run,
    byte for byte. Spawned, not forked: MuJoCo's and the BLAS threads' state is not copied.

    Args:
        config: The evaluation.
        folder: The run directory being written.
        workers: As `condition_workers`.
        show_progress: Progress bars (sequential) or a line per finished condition (parallel).

    Returns:
        Each condition's result (`run_and_analyse_condition`), in the config's order.
    """
    count = condition_workers(config, workers)
    if count == 1:
        return {
            c.name: run_and_analyse_condition(
                config, c, folder / "conditions" / c.name, show_progress
            )
            for c in config.conditions
        }
    start = time.perf_counter()
    if show_progress:
        print(
            f"{len(config.conditions)} conditions in {count} processes",
            file=sys.stderr,
            flush=True,
        )
    done: dict[str, ConditionResult] = {}
    pool = spawn_pool(count)
    try:
        futures = {
            pool.submit(
                run_and_analyse_condition, config, c, folder / "conditions" / c.name, False
            ): c.name
            for c in config.conditions
        }
        # A worker that dies breaks the pool: its future raises, it is not waited for forever.
        for future in concurrent.futures.as_completed(futures):
            name = futures[future]
            done[name] = future.result()
            if show_progress:
                # Conditions run side by side: no time left is guessed from the ones done.
                elapsed = time.perf_counter() - start
                left = len(futures) - len(done)
                print(
                    f"[{len(done)}/{len(futures)}] {name}: done after {elapsed:.0f} s"
                    + (f" ({left} still to finish)" if left else ""),
                    file=sys.stderr,
                    flush=True,
                )
    except concurrent.futures.process.BrokenProcessPool:
        stop_workers(pool)
        raise SimulationError(
            "a process running a condition died (killed, or out of memory)",
            hint="run the evaluation again, or with --workers 1",
        ) from None
    except BaseException:
        # On an error, Ctrl-C or SIGTERM the workers are stopped before the run directory is
        # removed, so that none writes into it afterwards.
        stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return {c.name: done[c.name] for c in config.conditions}


def run_evaluation(
    config: EvaluationConfig,
    out: Path,
    *,
    overwrite: bool = False,
    show_progress: bool = True,
    workers: int | None = None,
    report: bool = True,
) -> EvaluationSummary:
    """Run the protocol for every condition and write the run directory and its report.

    Args:
        config: The evaluation.
        out: The run directory to create.
        overwrite: Replace ``out`` if it exists.
        show_progress: Show progress bars.
        workers: Processes for the conditions (None: one per core, at most one per condition;
            1: this process). The tables do not depend on it.
        report: Build ``report.html`` and its figures (``exobench report`` builds it later).

    Returns:
        The summary (also ``summary.json``).
    """
    start = time.perf_counter()
    with run_directory(out, overwrite) as partial:
        write_resolved_config(partial / "config.yaml", config)
        results = run_conditions(config, partial, workers=workers, show_progress=show_progress)
        summary = summarise(config, results).timed(time.perf_counter() - start)
        write_json(partial / "summary.json", summary.as_json())
        write_performance_indicators(partial, summary)
        if report:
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
    import json

    try:
        json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise RunDirectoryError(
            f"{folder / 'summary.json'} is not JSON ({error})",
            hint="run the evaluation again; its summary was damaged",
        ) from None
    config = load_config(EvaluationConfig, folder / "config.yaml")
    return build_report(folder, condition_robot(config, config.conditions[0].load_kg))
