"""What `exobench human analyze` writes: summary, ratio table, per-trial series and plots."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from exobench.human.analysis import SessionAnalysis
from exobench.human.trial_analysis import TrialAnalysis
from exobench.io.run_directory import write_json
from exobench.io.timeseries import write_timeseries_csv


def write_ratio_table(path: Path, summary: dict[str, Any]) -> None:
    """The thesis's table: `τ_joint / max|τ_dyn|` per load, mean ± SD (and the truth, if any)."""
    lines = ["load_kg,ratio_mean,ratio_sd,ratio_mean_truth,ratio_sd_truth,trials"]
    for group in summary["per_load"].values():
        truth = [group.get("ratio_mean_truth"), group.get("ratio_sd_truth")]
        cells = ["" if v is None else f"{v:.4f}" for v in truth]
        lines.append(
            f"{group['load_kg']:g},{group['ratio_mean']:.4f},{group['ratio_sd']:.4f},"
            f"{cells[0]},{cells[1]},{' '.join(group['trials'])}"
        )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _draw_trial(axis: Any, result: TrialAnalysis, own_Nm: np.ndarray, legend: bool) -> None:
    """τ_dyn (blue, bottom-up dotted), the EMG-estimated τ_joint (red), the waist angle (green)."""
    axis.plot(result.times_s, result.tau_dyn_Nm, color="tab:blue", label="τ_dyn (inverse dynamics)")
    if result.tau_dyn_bottom_up_Nm is not None:
        axis.plot(
            result.times_s,
            result.tau_dyn_bottom_up_Nm,
            color="tab:blue",
            ls=":",
            lw=1,
            label="τ_dyn bottom-up (force plate)",
        )
    axis.plot(result.times_s, own_Nm, color="tab:red", label="τ_joint from EMG (Eq. 2.5)")
    axis.set_xlabel("time [s]")
    axis.set_ylabel("L5/S1 extension moment [N·m]")
    axis.axhline(0.0, color="0.7", lw=0.8)
    second = axis.twinx()
    second.plot(
        result.times_s, np.rad2deg(result.trunk_flexion_rad), color="tab:green", label="waist angle"
    )
    second.set_ylabel("waist (trunk) flexion [deg]", color="tab:green")
    if legend:
        lines = axis.get_legend_handles_labels()[0] + second.get_legend_handles_labels()[0]
        labels = axis.get_legend_handles_labels()[1] + second.get_legend_handles_labels()[1]
        axis.legend(lines, labels, loc="upper right", fontsize=8)


def plot_trial(path: Path, result: TrialAnalysis, own_Nm: np.ndarray, title: str) -> None:
    """One trial as in Figs. 2.7–2.8 of the thesis: τ_dyn, the EMG torque, the waist angle."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(7.5, 4.0))
    _draw_trial(axis, result, own_Nm, legend=True)
    axis.set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_load(
    path: Path,
    load_kg: float,
    trials: list[tuple[str, TrialAnalysis, np.ndarray]],
    group: dict[str, Any] | None,
) -> None:
    """Figs. 2.7 (5 kg) and 2.8 (10 kg) of the thesis: every trial of one load side by side.

    Without the device on the left, with it on the right; the title gives the load's ratio
    `τ_joint / max|τ_dyn|` over the supported window (mean ± SD).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    without = [t for t in trials if not t[1].config.device]
    with_device = [t for t in trials if t[1].config.device]
    rows = max(len(without), len(with_device), 1)
    figure, axes = plt.subplots(rows, 2, figsize=(13.0, 3.4 * rows), squeeze=False)
    for column, chosen in enumerate((without, with_device)):
        for row in range(rows):
            axis = axes[row][column]
            if row >= len(chosen):
                axis.set_visible(False)
                continue
            name, result, own = chosen[row]
            _draw_trial(axis, result, own, legend=row == 0 and column == 0)
            axis.set_title(name, fontsize=10)
    heading = f"{load_kg:g} kg: without the device (left), with it (right)"
    if group is not None:
        heading += (
            f"; τ_joint / max|τ_dyn| with the device {group['ratio_mean']:.3f} ± "
            f"{group['ratio_sd']:.3f}"
        )
    figure.suptitle(heading)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def write_analysis(out: Path, analysis: SessionAnalysis) -> dict[str, Any]:
    """Write everything into `out`; returns the summary as saved."""
    summary = analysis.summary.as_json()
    trials = {name: (r, analysis.own_torque_Nm[name]) for name, r in analysis.trials.items()}
    (out / "trials").mkdir()
    (out / "figures").mkdir()
    for name, (result, own) in trials.items():
        columns = ["time_s", "waistAngle_rad", "tauDyn_Nm", "tauJoint_Nm"]
        values = [result.times_s, result.trunk_flexion_rad, result.tau_dyn_Nm, own]
        if result.tau_dyn_bottom_up_Nm is not None:
            columns.append("tauDynBottomUp_Nm")
            values.append(result.tau_dyn_bottom_up_Nm)
        columns += [f"emg_{c}" for c in summary["channels"]]
        values += list(result.activities.T)
        write_timeseries_csv(out / "trials" / f"{name}.csv", columns, np.column_stack(values))
        kind = "with the device" if result.config.device else "without the device"
        plot_trial(
            out / "figures" / f"{name}.png",
            result,
            own,
            f"{name}: {result.config.load_kg:g} kg, {kind}",
        )
    loads = sorted({result.config.load_kg for result, _ in trials.values()})
    for load in loads:
        plot_load(
            out / "figures" / f"load_{load:g}kg.png",
            load,
            [(n, r, o) for n, (r, o) in trials.items() if r.config.load_kg == load],
            summary["per_load"].get(f"{load:g}kg"),
        )
    write_ratio_table(out / "ratio_table.csv", summary)
    write_json(out / "summary.json", summary)
    return summary
