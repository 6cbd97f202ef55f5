"""The contact scenario's figures: the force over time, and where the contacts are."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.estimation.contact.contact_estimator import ContactEstimate
from exobench.experiments.contact_run import ProbeTruth, match_contacts
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

LINE_REACH_M = 0.25
"""Half-length of a drawn line of action [m]."""


def plot_contact_force(
    path: Path,
    times: FloatArray,
    estimates: list[ContactEstimate],
    truths: list[ProbeTruth],
    on_N: float,
) -> None:
    """The estimated forces against the truth, the detected time shaded.

    Per axis the base rows' force against the probes' sum; per probe its force's norm against
    the estimated contact paired with it.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    estimated = np.array([e.force_N for e in estimates])
    detected = np.array([e.in_contact for e in estimates])
    total = np.sum([t.force_N for t in truths], axis=0)
    fig, axes = plt.subplots(3 + len(truths), 1, figsize=(9, 2.0 * (3 + len(truths))), sharex=True)
    rows = [(f"F{'xyz'[k]} [N]", estimated[:, k], total[:, k], "base rows") for k in range(3)]
    for i, truth in enumerate(truths):
        paired = np.full(len(estimates), np.nan)
        for k, estimate in enumerate(estimates):
            c = match_contacts(estimate, truths, k, on_N).get(i)
            if c is not None:
                paired[k] = float(np.linalg.norm(estimate.contacts[c].force_N))
        label = f"|F| {truth.name} [N]"
        rows.append((label, paired, np.linalg.norm(truth.force_N, axis=1), f"on {truth.link}"))
    for ax, (label, est, true, what) in zip(axes, rows, strict=True):
        ax.plot(times, true, "k-", lw=2, alpha=0.5, label="truth (the probes)")
        ax.plot(times, est, "C0-", lw=1, label=f"estimated ({what})")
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
        ax.set_ylabel(label)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    names = ", ".join(t.link for t in truths)
    axes[0].set_title(
        f"Contact force on {names}: estimated from the robot's sensors, and the truth"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_contact_where(
    path: Path,
    robot: RobotModel,
    estimates: list[ContactEstimate],
    truths: list[ProbeTruth],
    k: int | None,
) -> None:
    """The robot seen from the side and the front, the true and estimated contacts drawn.

    At reading ``k`` (`busiest_reading`); each contact with its line of action.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 6))
    if k is None:
        for ax in axes:
            ax.text(0.5, 0.5, "no contact was located", ha="center", transform=ax.transAxes)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        return
    estimate = estimates[k]
    model, data = robot.pinocchio, robot.create_data()
    pin.forwardKinematics(model, data, estimate.q)
    origins = np.array([data.oMi[j].translation for j in range(1, model.njoints)])
    parents = [int(model.parents[j]) for j in range(1, model.njoints)]

    def segment(point: FloatArray, force: FloatArray) -> FloatArray:
        direction = force / max(float(np.linalg.norm(force)), 1e-9)
        return np.array([point - LINE_REACH_M * direction, point + LINE_REACH_M * direction])

    for ax, (a, b, name) in zip(axes, ((0, 2, "side (x–z)"), (1, 2, "front (y–z)")), strict=True):
        for j, parent in enumerate(parents, start=1):
            if parent > 0:
                start, end = data.oMi[parent].translation, data.oMi[j].translation
                ax.plot([start[a], end[a]], [start[b], end[b]], "-", color="0.6", lw=2)
        ax.plot(origins[:, a], origins[:, b], ".", color="0.4", ms=3)
        for n, truth in enumerate(truths):
            if not np.any(truth.force_N[k]):
                continue
            ends = segment(truth.point_m[k], truth.force_N[k])
            ax.plot(ends[:, a], ends[:, b], "k--", lw=1.5, label="true line" if n == 0 else None)
            ax.plot(*truth.point_m[k][[a, b]], "ko", ms=8, label="true point" if n == 0 else None)
        for n, contact in enumerate(estimate.contacts):
            ends = segment(contact.point_m, contact.force_N)
            ax.plot(
                ends[:, a], ends[:, b], "C3-", lw=1.5, label="estimated line" if n == 0 else None
            )
            ax.plot(
                *contact.point_m[[a, b]], "C3x", ms=10, mew=2, label=f"estimated ({contact.link})"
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
