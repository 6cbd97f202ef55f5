"""The validation's outputs: the error table, its summary per case, and one figure."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np

from exobench.evaluation.validation import JOINTS, ValidationConfig
from exobench.io.run_directory import write_json, write_resolved_config

TABLE_COLUMNS = (
    "run",
    "case",
    "seed",
    "condition",
    "joint",
    "verdict",
    "truth_rms_error_pct",
    "truth_peak_error_pct",
    "replay_max_error_deg",
)


def _stats(values: list[float]) -> dict[str, float | None]:
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return {"mean": None, "sd": None, "max": None}
    return {
        "mean": float(np.mean(finite)),
        "sd": float(np.std(finite, ddof=1)) if len(finite) > 1 else 0.0,
        "max": float(np.max(finite)),
    }


def validation_summary(config: ValidationConfig, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per case and joint, the errors' mean, SD and worst over seeds and conditions; verdicts.

    A case passes when every run's verdict is ``ok`` and the waist's worst RMS and peak errors
    are within the case's bounds.
    """
    cases: dict[str, Any] = {}
    for case in config.cases:
        mine = [r for r in rows if r["case"] == case.name]
        joints = {}
        for joint in JOINTS:
            of_joint = [r for r in mine if r["joint"] == joint]
            joints[joint] = {
                "rms_error_pct": _stats([r["truth_rms_error_pct"] for r in of_joint]),
                "peak_error_pct": _stats([r["truth_peak_error_pct"] for r in of_joint]),
            }
        waist = joints["waist"]
        problems = sorted(
            {f"{r['run']} {r['condition']}: {r['verdict']}" for r in mine if r["verdict"] != "ok"}
        )
        rms, peak = waist["rms_error_pct"]["max"], waist["peak_error_pct"]["max"]
        if rms is None or rms > case.rms_error_max_pct:
            problems.append(f"waist RMS error {_pct(rms)} > {case.rms_error_max_pct:g} %")
        if peak is None or peak > case.peak_error_max_pct:
            problems.append(f"waist peak error {_pct(peak)} > {case.peak_error_max_pct:g} %")
        cases[case.name] = {
            "runs": len({r["run"] for r in mine}),
            "joints": joints,
            "replay_max_error_deg": _stats([r["replay_max_error_deg"] for r in mine])["max"],
            "bounds_pct": {"rms": case.rms_error_max_pct, "peak": case.peak_error_max_pct},
            "verdict": "ok" if not problems else "; ".join(problems),
        }
    passed = all(c["verdict"] == "ok" for c in cases.values())
    return {"cases": cases, "verdict": "ok" if passed else "failed"}


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f} %"


def write_error_table(path: Path, rows: list[dict[str, Any]]) -> None:
    """The error table as CSV, one row per run, condition and joint."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=TABLE_COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow(
                {k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()}
            )


def plot_validation(path: Path, config: ValidationConfig, rows: list[dict[str, Any]]) -> None:
    """Waist and hip extraction errors per case, every run a dot, the case's bounds as bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [c.name for c in config.cases]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=False)
    for ax, key, title in (
        (axes[0], "truth_rms_error_pct", "RMS error against the truth"),
        (axes[1], "truth_peak_error_pct", "peak error against the truth"),
    ):
        for j, joint in enumerate(JOINTS):
            for i, name in enumerate(names):
                values = [
                    r[key]
                    for r in rows
                    if r["case"] == name and r["joint"] == joint and math.isfinite(r[key])
                ]
                x = np.full(len(values), i + (j - 1) * 0.22)
                ax.plot(
                    x, values, "o", ms=4, alpha=0.75, color=f"C{j}", label=joint if i == 0 else None
                )
        for i, case in enumerate(config.cases):
            bound = (
                case.rms_error_max_pct if key.startswith("truth_rms") else case.peak_error_max_pct
            )
            ax.hlines(bound, i - 0.4, i + 0.4, colors="k", linestyles="--", lw=1)
        ax.set_xticks(range(len(names)), names, rotation=20)
        ax.set_ylabel("error [%]")
        ax.set_title(title + " (dashed: the waist's bound)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_validation(
    folder: Path, config: ValidationConfig, rows: list[dict[str, Any]]
) -> dict[str, Any]:
    """``config.yaml``, ``errors.csv``, ``summary.json`` and ``validation.png`` in ``folder``."""
    write_resolved_config(folder / "config.yaml", config)
    write_error_table(folder / "errors.csv", rows)
    summary = validation_summary(config, rows)
    write_json(folder / "summary.json", summary)
    plot_validation(folder / "validation.png", config, rows)
    return summary
