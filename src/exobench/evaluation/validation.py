"""`run_validation`: the demo's evaluation under a matrix of sensing conditions, against the truth.

A figure extracted from ideal sensors says little about one a lab can sign. `exobench validate`
runs the same evaluation (the demo's unless a base config is given) under several sensing
conditions (sensor noise, joint friction, an imperfect model in the controller, HRP-4-like
sensing with all of them), each with several seeds (noise, model error and offsets drawn anew),
and tabulates the waist's and the hips' extraction errors against the simulator's truth.

Every run is an ordinary evaluation run directory under ``D/runs/<case>-seed<k>/``; the runs
are independent and go to worker processes when the machine has the cores (the same numbers as
one after the other: each run's randomness comes from its own seeds).
"""

from __future__ import annotations

import concurrent.futures
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import Field, model_validator

from exobench.evaluation.config import EvaluationConfig
from exobench.evaluation.process_pool import spawn_pool, stop_workers
from exobench.io.config_file import MAX_SEED, StrictConfig, require_unique
from exobench.robot.inertial_error import InertialErrorConfig
from exobench.sim.config import NoiseConfig, TorqueSensingConfig

JOINTS = ("waist", "hip_right", "hip_left")
"""The assisted joints whose extraction errors are tabulated."""


class SensingCase(StrictConfig):
    """One sensing condition of the matrix.

    Attributes:
        name: Its name (a folder name: letters, digits, ``-`` and ``_``).
        joint_torque_noise_Nm: Joint torque noise, standard deviation [N·m].
        encoder_noise_rad: Encoder noise, standard deviation [rad].
        friction_Nm: Coulomb friction on every joint, in the plant [N·m].
        mass_error_rel: Relative mass error of the controller's model, standard deviation [-].
        com_error_m: Centre-of-mass error of the controller's model, per axis [m].
        torque_bias_Nm: Spread of the torque readings' constant offsets [N·m].
        torque_quantization_Nm: Resolution of the torque readings [N·m].
        rms_error_max_pct: Largest waist RMS error this case accepts [%] (the verdict).
        peak_error_max_pct: Largest waist peak error this case accepts [%].
    """

    name: str = Field(pattern=r"^[A-Za-z0-9_-]{1,40}$")
    joint_torque_noise_Nm: float = Field(default=0.0, ge=0.0)
    encoder_noise_rad: float = Field(default=0.0, ge=0.0)
    friction_Nm: float = Field(default=0.0, ge=0.0)
    mass_error_rel: float = Field(default=0.0, ge=0.0, le=0.3)
    com_error_m: float = Field(default=0.0, ge=0.0, le=0.05)
    torque_bias_Nm: float = Field(default=0.0, ge=0.0)
    torque_quantization_Nm: float = Field(default=0.0, ge=0.0)
    rms_error_max_pct: float = Field(default=3.0, gt=0.0)
    peak_error_max_pct: float = Field(default=5.0, gt=0.0)

    @property
    def random(self) -> bool:
        """Whether seeds change anything (noise, model error or offsets are on)."""
        return any(
            v > 0.0
            for v in (
                self.joint_torque_noise_Nm,
                self.encoder_noise_rad,
                self.mass_error_rel,
                self.com_error_m,
                self.torque_bias_Nm,
            )
        )

    def evaluation(self, base: EvaluationConfig, seed: int) -> EvaluationConfig:
        """``base`` under this sensing condition, its random parts drawn from ``seed``."""
        sim = base.sim
        # The same friction on every joint, the default's and each one set apart alike
        # (friction_Nm is validated here, so the copies need no second validation).
        rubbing = {"frictionloss_Nm": self.friction_Nm}
        joints = sim.joints.model_copy(
            update={
                "default": sim.joints.default.model_copy(update=rubbing),
                "joints": {
                    name: dynamics.model_copy(update=rubbing)
                    for name, dynamics in sim.joints.joints.items()
                },
            }
        )
        noise = NoiseConfig.model_validate(
            {
                **sim.noise.model_dump(),
                "seed": seed,
                "joint_torque_Nm": self.joint_torque_noise_Nm,
                "encoder_rad": self.encoder_noise_rad,
            }
        )
        sensing = TorqueSensingConfig(
            bias_Nm=self.torque_bias_Nm, quantization_Nm=self.torque_quantization_Nm
        )
        model_error = InertialErrorConfig(
            mass_rel=self.mass_error_rel, com_m=self.com_error_m, seed=seed
        )
        return base.model_copy(
            update={
                "sim": sim.model_copy(
                    update={"joints": joints, "noise": noise, "torque_sensing": sensing}
                ),
                "robot": base.robot.model_copy(update={"model_error": model_error}),
                "render": False,
            }
        )


def default_cases() -> tuple[SensingCase, ...]:
    """The matrix of METHOD.md's sensing conditions, HRP-4-like last."""
    return (
        SensingCase(name="ideal", rms_error_max_pct=1.0, peak_error_max_pct=3.0),
        SensingCase(name="torque-noise", joint_torque_noise_Nm=1.0),
        SensingCase(name="friction", friction_Nm=1.0),
        SensingCase(name="model-error", mass_error_rel=0.1, com_error_m=0.005),
        SensingCase(
            name="hrp4-like",
            joint_torque_noise_Nm=1.0,
            friction_Nm=1.0,
            mass_error_rel=0.1,
            com_error_m=0.005,
            torque_bias_Nm=0.2,
            torque_quantization_Nm=0.05,
        ),
    )


class ValidationConfig(StrictConfig):
    """The validation matrix.

    Attributes:
        evaluation: The evaluation validated (the demo's by default).
        cases: The sensing conditions.
        seeds: Seeds per case whose noise, model error or offsets are random (a case without
            any runs once: every seed would give the same numbers).
        first_seed: The first seed; the others follow it.
    """

    evaluation: EvaluationConfig = Field(default_factory=EvaluationConfig)
    cases: tuple[SensingCase, ...] = Field(default_factory=default_cases, min_length=1)
    seeds: int = Field(default=5, ge=1, le=100)
    first_seed: int = Field(default=1, ge=0, le=MAX_SEED)

    @model_validator(mode="after")
    def _unique_names(self) -> ValidationConfig:
        require_unique([c.name for c in self.cases], "case names")
        return self

    def runs(self) -> list[tuple[str, SensingCase, int]]:
        """Every run of the matrix: its folder name, its case and its seed."""
        runs = []
        for case in self.cases:
            count = self.seeds if case.random else 1
            for k in range(count):
                seed = self.first_seed + k
                runs.append((f"{case.name}-seed{seed}", case, seed))
        return runs


def _run_one(config: EvaluationConfig, folder: Path) -> dict[str, Any]:
    """One evaluation of the matrix (in a worker process): its summary as JSON."""
    from exobench.evaluation.evaluate import run_evaluation

    # The matrix's runs share the cores already: each runs its conditions in its own process.
    summary: dict[str, Any] = run_evaluation(
        config, folder, show_progress=False, workers=1
    ).as_json()
    return summary


def error_rows(
    run: str, case: SensingCase, seed: int, summary: dict[str, Any]
) -> list[dict[str, Any]]:
    """The table rows of one run: one per condition and tabulated joint."""
    rows = []
    for condition in summary["condition_names"]:
        result = summary[condition]
        assist = result.get("assist") or {}
        for joint in JOINTS:
            figures = assist.get(joint) or {}
            rows.append(
                {
                    "run": run,
                    "case": case.name,
                    "seed": seed,
                    "condition": condition,
                    "joint": joint,
                    "verdict": result["verdict"],
                    "truth_rms_error_pct": _number(figures.get("truth_rms_error_pct")),
                    "truth_peak_error_pct": _number(figures.get("truth_peak_error_pct")),
                    "replay_max_error_deg": _number(result.get("replay_max_error_deg")),
                }
            )
    return rows


def _number(value: Any) -> float:
    return float(value) if value is not None else math.nan


def run_validation(
    config: ValidationConfig,
    folder: Path,
    *,
    workers: int | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every evaluation of the matrix into ``folder/runs`` and return the error table.

    Args:
        config: The matrix.
        folder: An existing folder (the validation's partial run directory).
        workers: Worker processes (None: one per core, at most one per run; 1: in this process).
        progress: Called with a line of text as each run finishes.

    Returns:
        The table's rows (`error_rows` of every run, in the matrix's order).
    """
    say = progress or (lambda _: None)
    runs = config.runs()
    (folder / "runs").mkdir()
    jobs = {
        name: (case, seed, case.evaluation(config.evaluation, seed)) for name, case, seed in runs
    }
    count = workers or min(os.cpu_count() or 1, len(runs))
    results: dict[str, dict[str, Any]] = {}
    start = time.perf_counter()

    def done(name: str, summary: dict[str, Any]) -> None:
        results[name] = summary
        elapsed = time.perf_counter() - start
        left = elapsed / len(results) * (len(runs) - len(results))
        verdicts = ", ".join(f"{c}: {summary[c]['verdict']}" for c in summary["condition_names"])
        say(f"[{len(results)}/{len(runs)}] {name}: {verdicts} ({left:.0f} s left)")

    if count <= 1:
        for name, (_, _, evaluation) in jobs.items():
            done(name, _run_one(evaluation, folder / "runs" / name))
    else:
        # Spawned workers: MuJoCo and the BLAS threads of this process are not forked.
        with spawn_pool(count) as pool:
            futures = {
                pool.submit(_run_one, evaluation, folder / "runs" / name): name
                for name, (_, _, evaluation) in jobs.items()
            }
            try:
                for future in concurrent.futures.as_completed(futures):
                    done(futures[future], future.result())
            except BaseException:
                # Ctrl-C or SIGTERM: the runs under way are stopped, not waited for.
                stop_workers(pool)
                raise
    rows = []
    for name, (case, seed, _) in jobs.items():
        rows.extend(error_rows(name, case, seed, results[name]))
    return rows
