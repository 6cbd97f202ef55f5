"""The report's figures, drawn from a run directory's tables (thesis Figs. 6.2–6.8, 5.5)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from exobench.evaluation.metrics import ConditionTables, key_joints
from exobench.robot.model import RobotModel

Phases = dict[str, tuple[float, float]]
PHASE_COLORS = {"lift": "tab:green", "hold": "tab:blue", "lower": "tab:red"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _shade(ax: Any, phases: Phases) -> None:
    for name, (t0, t1) in phases.items():
        ax.axvspan(t0, t1, color=PHASE_COLORS.get(name, "0.8"), alpha=0.08)


def torque_comparison(
    path: Path, robot: RobotModel, tables: ConditionTables, phases: Phases, title: str
) -> None:
    """Waist, hip and knee torque with and without the device (thesis Figs. 6.2–6.5)."""
    plt = _pyplot()
    keys = key_joints(robot)
    joints = [keys[k] for k in ("waist", "hip_right", "knee_right") if k in keys]
    fig, axes = plt.subplots(len(joints), 1, figsize=(8.5, 2.6 * len(joints)), sharex=True)
    t = tables.with_device[:, 0]
    for ax, joint in zip(np.atleast_1d(axes), joints, strict=True):
        _shade(ax, phases)
        ax.plot(t, tables.torque(tables.without_device, joint), label="without device (step 2)")
        ax.plot(t, tables.torque(tables.with_device, joint), label="with device (step 1)")
        ax.set_ylabel(f"{joint} [N·m]")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].legend(loc="lower right", fontsize=8)
    np.atleast_1d(axes)[0].set_title(f"{title}: joint torque (+ = joint's positive direction)")
    np.atleast_1d(axes)[-1].set_xlabel("time [s] (shaded: lift, hold, lower)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def assist_by_condition(
    path: Path, robot: RobotModel, conditions: dict[str, ConditionTables], phases: Phases
) -> None:
    """The extracted waist assist for each load, with the simulator's truth dashed."""
    plt = _pyplot()
    joint = robot.description.waist_pitch_joint or ""
    index = 1 + robot.joint_names.index(joint)
    fig, ax = plt.subplots(figsize=(8.5, 3.6))
    for name, tables in conditions.items():
        line = ax.plot(tables.assist[:, 0], tables.assist[:, index], label=f"{name}: extracted")
        ax.plot(
            tables.truth[:, 0],
            tables.truth[:, index],
            ls="--",
            color=line[0].get_color(),
            label=f"{name}: truth",
        )
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{joint} assist [N·m]\n(− = extension: lifts the trunk)")
    ax.set_title("Assist torque at the waist: without − with the device")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def all_joints(path: Path, robot: RobotModel, tables: ConditionTables, title: str) -> None:
    """Every joint with and without the device (thesis Figs. 6.7–6.8), trunk and legs first."""
    plt = _pyplot()
    groups = robot.description.joint_groups
    first = [*groups.get("waist", ()), *groups.get("right_leg", ()), *groups.get("left_leg", ())]
    joints = [*first, *(n for n in robot.joint_names if n not in first)]
    cols = 6
    rows = int(np.ceil(len(joints) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(15, 2.3 * rows), sharex=True)
    t = tables.with_device[:, 0]
    for ax, joint in zip(axes.ravel(), joints, strict=False):
        ax.plot(t, tables.torque(tables.without_device, joint), lw=1, label="without")
        ax.plot(t, tables.torque(tables.with_device, joint), lw=1, label="with")
        ax.set_title(joint, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[len(joints) :]:
        ax.axis("off")
    axes.ravel()[0].legend(fontsize=7)
    # Fixed margins [in]: tight_layout measured every tick label of the 44 panels, half of the
    # figure's 4 s and most of the report's time.
    height = 2.3 * rows
    fig.suptitle(f"{title}: all joint torques [N·m]", y=1.0 - 0.15 / height, va="top")
    fig.subplots_adjust(
        left=0.035,
        right=0.995,
        bottom=0.3 / height,
        top=1.0 - 0.75 / height,
        wspace=0.3,
        hspace=0.42,
    )
    fig.savefig(path, dpi=80)
    plt.close(fig)


def interaction_plane(path: Path, tables: ConditionTables, title: str) -> None:
    """The x–τ plane of step 1: ``f_trg(x)`` and the state ``(x, τ̂_ast)``."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot(tables.reference[:, 0], tables.reference[:, 1], lw=2, label="f_trg(x) (no device)")
    if tables.reference.shape[1] > 2 and not np.allclose(
        tables.reference[:, 2], tables.reference[:, 1]
    ):
        ax.plot(
            tables.reference[:, 0],
            tables.reference[:, 2],
            "--",
            lw=1.5,
            label="the device's part (the person's own share taken off)",
        )
    ax.plot(tables.controller[:, 1], tables.controller[:, 3], lw=1, label="state (x, τ̂_ast)")
    ax.set_xlabel("path parameter x [-]")
    ax.set_ylabel("waist torque [N·m]")
    ax.set_title(f"{title}: x–τ plane")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def assist_vs_flexion(path: Path, indices: dict[str, dict[str, Any]]) -> None:
    """Assist torque against trunk flexion, per phase and condition (JIS-style)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for condition, values in indices.items():
        for phase, rows in values["assist_vs_trunk_flexion"].items():
            if rows:
                ax.plot(
                    [r["flexion_deg"] for r in rows],
                    [-r["assist_Nm"] for r in rows],
                    marker="o",
                    label=f"{condition} {phase}",
                )
    ax.set_xlabel("trunk flexion [deg]")
    ax.set_ylabel("assist torque [N·m] (+ = extension)")
    ax.set_title("Assist against trunk flexion (approx. JIS B 8456-1)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def device_state(
    path: Path,
    state_columns: list[str],
    state: np.ndarray,
    controller: np.ndarray,
    faults: list[str],
    starts_s: list[float],
    title: str,
) -> None:
    """The device's valve and pressure, each side's hinge torque, and the path parameter.

    Each injected fault is a dashed line at its start, named in the legend.
    """
    plt = _pyplot()
    column = {name: i for i, name in enumerate(state_columns)}
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True)
    t = state[:, 0]
    if "pressure_MPa" in column:
        axes[0].plot(t, state[:, column["pressure_MPa"]], lw=1.2, label="pressure [MPa]")
    if "valve_open" in column:
        axes[0].plot(
            t, 0.1 * state[:, column["valve_open"]], lw=1, ls=":", label="valve open (0.1)"
        )
    axes[0].set_ylabel("pressure [MPa]")
    for side in ("right", "left"):
        name = f"hinge_{side}_extension_torque_Nm"
        if name in column:
            axes[1].plot(t, state[:, column[name]], lw=1.2, label=f"{side} hinge")
    axes[1].set_ylabel("hinge extension\ntorque [N·m]")
    axes[2].plot(controller[:, 0], controller[:, 1], lw=1.2, color="k", label="x")
    axes[2].set_ylabel("path parameter x [-]")
    axes[2].set_xlabel("time [s]")
    for k, (fault, start) in enumerate(zip(faults, starts_s, strict=True)):
        for ax in axes:
            ax.axvline(
                start, color=f"C{3 + k}", ls="--", lw=1, label=fault if ax is axes[0] else None
            )
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right")
    axes[0].set_title(f"{title}: the device's state")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
