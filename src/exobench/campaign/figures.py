"""The campaign report's figures: the spread over replicates, device against device, the error."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from exobench.campaign.results import WHOLE_MOTION
from exobench.campaign.statistics import group_key

JOINT = "waist"
"""The joint the figures show: the lumbar device's assisted joint."""

PHASE_ORDER = (WHOLE_MOTION, "lift", "hold", "lower")


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def group_label(levels: tuple[Any, ...], factors: list[str], condition: str | None) -> str:
    """``device=pneumatic · load_kg=4`` (and the condition, where there are several)."""
    parts = [f"{name}={level}" for name, level in zip(factors, levels, strict=True)]
    if condition is not None:
        parts.append(condition)
    return " · ".join(parts) or "all points"


def _samples(
    rows: list[dict[str, Any]], factors: list[str], phase: str, figure: str, by_condition: bool
) -> dict[str, list[float]]:
    """The replicates' values of one figure at the waist, per group, in the rows' order."""
    groups: dict[str, list[float]] = {}
    for row in rows:
        if row["joint"] != JOINT or row["phase"] != phase or row["verdict"] != "ok":
            continue
        label = group_label(
            group_key(row, factors), factors, row["condition"] if by_condition else None
        )
        value = float(row[figure])
        if math.isfinite(value):
            groups.setdefault(label, []).append(value)
    return groups


def phases_present(rows: list[dict[str, Any]]) -> list[str]:
    """The phases the rows have, in the protocol's order."""
    found = {row["phase"] for row in rows if row["phase"] is not None}
    return [phase for phase in PHASE_ORDER if phase in found]


def _colors(labels: list[str]) -> list[Any]:
    plt = _pyplot()
    # The first factor's level decides the colour: one colour per device (say).
    firsts = [label.split(" · ")[0] for label in labels]
    palette = {first: plt.cm.tab10(i % 10) for i, first in enumerate(dict.fromkeys(firsts))}
    return [palette[first] for first in firsts]


def assist_boxes(
    path: Path, rows: list[dict[str, Any]], factors: list[str], by_condition: bool
) -> bool:
    """Box plots of the waist's mean assist per phase, one box per group, over the replicates.

    Returns:
        Whether there was anything to draw (no file otherwise).
    """
    phases = phases_present(rows)
    panels = [(p, _samples(rows, factors, p, "mean_Nm", by_condition)) for p in phases]
    panels = [(p, groups) for p, groups in panels if groups]
    if not panels:
        return False
    plt = _pyplot()
    width = max(6.0, 0.9 * max(len(groups) for _, groups in panels) + 2.0)
    fig, axes = plt.subplots(len(panels), 1, figsize=(width, 2.9 * len(panels)), squeeze=False)
    for ax, (phase, groups) in zip(axes[:, 0], panels, strict=True):
        labels = list(groups)
        boxes = ax.boxplot([groups[label] for label in labels], patch_artist=True, widths=0.6)
        for patch, color in zip(boxes["boxes"], _colors(labels), strict=True):
            patch.set_facecolor(color)
            patch.set_alpha(0.45)
        for i, label in enumerate(labels, start=1):
            values = groups[label]
            jitter = np.linspace(-0.12, 0.12, len(values)) if len(values) > 1 else [0.0]
            ax.plot(i + np.asarray(jitter), values, "k.", markersize=4)
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=20, ha="right", fontsize=8)
        ax.set_ylabel("waist assist\nmean [N·m]")
        ax.set_title(f"{phase}: waist assist over the replicates", fontsize=10)
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def assist_intervals(
    path: Path, groups: list[dict[str, Any]], factors: list[str], by_condition: bool
) -> bool:
    """The waist's mean assist per phase with its 95 % interval, one series per group.

    Args:
        path: The PNG.
        groups: `group_spreads` of ``mean_Nm``.
        factors: The factor axes.
        by_condition: Whether the groups are told apart by condition too.

    Returns:
        Whether there was anything to draw.
    """
    waist = [g for g in groups if g["joint"] == JOINT and g["n"] > 0]
    if not waist:
        return False
    phases = [p for p in PHASE_ORDER if any(g["phase"] == p for g in waist)]
    series: dict[str, dict[str, dict[str, Any]]] = {}
    for g in waist:
        label = group_label(
            tuple(g[f] for f in factors), factors, g["condition"] if by_condition else None
        )
        series.setdefault(label, {})[g["phase"]] = g
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    offsets = np.linspace(-0.3, 0.3, len(series)) if len(series) > 1 else [0.0]
    for (label, by_phase), offset, color in zip(
        series.items(), offsets, _colors(list(series)), strict=True
    ):
        x, y, low, high = [], [], [], []
        for i, phase in enumerate(phases):
            if phase not in by_phase:
                continue
            g = by_phase[phase]
            x.append(i + offset)
            y.append(g["mean"])
            ok = math.isfinite(g["ci_low"])
            low.append(g["mean"] - g["ci_low"] if ok else 0.0)
            high.append(g["ci_high"] - g["mean"] if ok else 0.0)
        ax.errorbar(x, y, yerr=[low, high], fmt="o", capsize=3, color=color, label=label)
    ax.set_xticks(range(len(phases)), phases)
    ax.set_ylabel("waist assist mean [N·m]")
    ax.set_title("Mean over the replicates, 95 % confidence interval (Student's t)", fontsize=10)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def extraction_error(path: Path, rows: list[dict[str, Any]], axes_names: list[str]) -> bool:
    """The waist's extraction error (RMS, % of the true peak) against each axis's levels.

    One panel per axis with more than one level: a box per level, pooled over the other axes
    and the replicates, so that a sensing axis (noise, friction, model error) shows what it does
    to the error.

    Returns:
        Whether there was anything to draw.
    """
    whole = [
        r
        for r in rows
        if r["joint"] == JOINT and r["phase"] == WHOLE_MOTION and r["verdict"] == "ok"
    ]
    panels = []
    for name in axes_names:
        levels: dict[str, list[float]] = {}
        for row in whole:
            value = float(row["truth_rms_error_pct"])
            if math.isfinite(value):
                levels.setdefault(str(row[name]), []).append(value)
        if len(levels) > 1 or (len(axes_names) == 1 and levels):
            panels.append((name, levels))
    if not panels:
        return False
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels) + 1.0, 3.6), squeeze=False)
    for ax, (name, levels) in zip(axes[0], panels, strict=True):
        labels = list(levels)
        ax.boxplot([levels[label] for label in labels], widths=0.6)
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=20, ha="right", fontsize=8)
        ax.set_xlabel(name)
        ax.set_title(f"by {name}", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].set_ylabel("waist extraction error\n[% RMS of the true peak]")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True
