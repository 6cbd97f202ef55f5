"""The contact scenario's figures: the force over time, and where the contact is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.estimation.contact.contact_estimator import ContactEstimate
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def plot_contact_force(
    path: Path,
    times: FloatArray,
    estimates: list[ContactEstimate],
    true_force: FloatArray,
    link: str,
) -> None:
    """Estimated against true force, per axis and in norm, the detected time shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    estimated = np.array([e.force_N for e in estimates])
    detected = np.array([e.in_contact for e in estimates])
    fig, axes = plt.subplots(4, 1, figsize=(9, 8), sharex=True)
    series = [*(("x", estimated[:, k], true_force[:, k]) for k in range(3))]
    series.append(("norm", np.linalg.norm(estimated, axis=1), np.linalg.norm(true_force, axis=1)))
    for ax, (label, est, truth) in zip(axes, series, strict=True):
        ax.plot(times, truth, "k-", lw=2, alpha=0.5, label="truth (the probe)")
        ax.plot(times, est, "C0-", lw=1, label="estimated (base rows)")
        ax.fill_between(
            times,
            0,
            1,
            where=detected,
            transform=ax.get_xaxis_transform(),
            color="C1",
            alpha=0.15,
            label="contact detected",
        )
        ax.set_ylabel(f"F {label} [N]" if label == "norm" else f"F{label} [N]")
        ax.grid(alpha=0.3)
    axes[1].set_ylabel("Fy [N]")
    axes[2].set_ylabel("Fz [N]")
    axes[0].legend(fontsize=8, loc="upper left")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"Contact force on {link}: estimated from the robot's sensors, and the truth")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_contact_where(
    path: Path,
    robot: RobotModel,
    estimates: list[ContactEstimate],
    true_force: FloatArray,
    true_point: FloatArray,
) -> None:
    """The robot seen from the side and the front at mid-contact, true and estimated contacts."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    located = [k for k, e in enumerate(estimates) if e.in_contact and e.line is not None]
    fig, axes = plt.subplots(1, 2, figsize=(10, 6))
    if not located:
        for ax in axes:
            ax.text(0.5, 0.5, "no contact was detected", ha="center", transform=ax.transAxes)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        return
    k = located[len(located) // 2]
    estimate = estimates[k]
    model, data = robot.pinocchio, robot.create_data()
    pin.forwardKinematics(model, data, estimate.q)
    origins = np.array([data.oMi[j].translation for j in range(1, model.njoints)])
    parents = [int(model.parents[j]) for j in range(1, model.njoints)]
    reach = 0.25
    line = estimate.line
    assert line is not None
    truth_direction = true_force[k] / max(float(np.linalg.norm(true_force[k])), 1e-9)
    for ax, (a, b, name) in zip(axes, ((0, 2, "side (x–z)"), (1, 2, "front (y–z)")), strict=True):
        for j, parent in enumerate(parents, start=1):
            if parent > 0:
                start, end = data.oMi[parent].translation, data.oMi[j].translation
                ax.plot([start[a], end[a]], [start[b], end[b]], "-", color="0.6", lw=2)
        ax.plot(origins[:, a], origins[:, b], ".", color="0.4", ms=3)
        ends = np.array(
            [true_point[k] - reach * truth_direction, true_point[k] + reach * truth_direction]
        )
        ax.plot(ends[:, a], ends[:, b], "k--", lw=1.5, label="true line of action")
        ax.plot(true_point[k][a], true_point[k][b], "ko", ms=8, label="true point")
        nearest = (
            line.point_m + np.dot(true_point[k] - line.point_m, line.direction) * line.direction
        )
        ends = np.array([nearest - reach * line.direction, nearest + reach * line.direction])
        ax.plot(ends[:, a], ends[:, b], "C3-", lw=1.5, label="estimated line of action")
        if estimate.point is not None:
            ax.plot(
                estimate.point.point_m[a],
                estimate.point.point_m[b],
                "C3x",
                ms=10,
                mew=2,
                label=f"estimated point ({estimate.point.link})",
            )
        centre = float(np.mean(origins[:, a]))
        ax.set_xlim(centre - 0.6, centre + 0.6)
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.grid(alpha=0.3)
        ax.set_xlabel(f"{'xyz'[a]} [m]")
        ax.set_ylabel("z [m]")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle(f"Where the robot is touched, t = {estimate.time_s:.2f} s")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
