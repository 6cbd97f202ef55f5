"""The plots of a lift run: ``x(t)``, torques and the observer; the x–τ interaction plane."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from exobench.experiments.lift_setup import LiftSetup
from exobench.experiments.scenario import ScenarioRun
from exobench.experiments.sensor_table import sensor_columns
from exobench.motion.path_table import PathTable
from exobench.robot.model import RobotModel


def plot_run(
    path: Path,
    robot: RobotModel,
    setup: LiftSetup,
    run: ScenarioRun,
    controller_log: np.ndarray,
) -> None:
    """``x(t)``, the waist motor torque, and ``τ̂_ast`` against the truth and ``f(x)``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = sensor_columns(robot)
    series, device_truth, device_columns = run.series, run.device_truth, run.device_columns
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 8.5), sharex=True)
    t = controller_log[:, 0]
    axes[0].plot(t, controller_log[:, 1], label="x")
    for name, start, end in setup.path.phases:
        axes[0].axhspan(start, end, alpha=0.08, color={"lift": "g", "hold": "b"}.get(name, "r"))
    axes[0].set_ylabel("path parameter x [-]")
    axes[0].set_ylim(-0.05, 1.05)
    axes[0].set_title(f"{robot.description.name}: lift with {type(setup.tracker).__name__}")
    axes[1].plot(series[:, 0], series[:, columns.index(f"jointTorques_{setup.joint}_Nm")])
    axes[1].set_ylabel(f"{setup.joint} motor torque [N·m]\n(+ = bending forward)")
    axes[2].plot(t, controller_log[:, 4], label="f(x): needed without device")
    axes[2].plot(t, controller_log[:, 3], label="τ̂_ast: observer")
    column = f"device_tau_{setup.joint}_Nm"
    if column in device_columns:
        axes[2].plot(
            device_truth[:, 0],
            device_truth[:, device_columns.index(column)],
            ls="--",
            label="device on the joint (truth)",
        )
    axes[2].set_ylabel(f"{setup.joint} torque [N·m]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(loc="lower right")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_interaction_plane(path: Path, setup: LiftSetup, controller_log: np.ndarray) -> None:
    """The x–τ plane: ``f_trg(x)``, the state ``(x, τ̂_ast)`` over time, and the vector field."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reference: PathTable = setup.reference
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    field = setup.field
    lo, hi = float(reference.values.min()), float(reference.values.max())
    margin = 0.25 * (hi - lo)
    if field is not None:
        xs = np.linspace(0.0, 1.0, 25)
        taus = np.linspace(lo - margin, hi + margin, 17)
        u = np.zeros((taus.size, xs.size))
        v = np.zeros_like(u)
        for a, tau in enumerate(taus):
            for b, xv in enumerate(xs):
                vector = field.at(float(xv), float(tau))
                u[a, b], v[a, b] = vector.x_rate, vector.eta_rate * field.span
        ax.quiver(xs, taus, u, v, color="0.6", angles="xy", width=0.003)
    ax.plot(reference.x_grid, reference.values[:, 0], lw=2, label="f_trg(x) (no device)")
    if field is not None and not np.allclose(field.curve_Nm, reference.values[:, 0]):
        ax.plot(
            field.x,
            field.curve_Nm,
            "--",
            lw=1.5,
            label="the device's part (the person's own share taken off)",
        )
    ax.plot(controller_log[:, 1], controller_log[:, 3], lw=1.2, label="state (x, τ̂_ast)")
    ax.set_xlabel("path parameter x [-]")
    ax.set_ylabel(f"{setup.joint} torque [N·m] (+ = bending forward)")
    ax.set_ylim(lo - margin, hi + margin)
    ax.legend(loc="lower center")
    ax.set_title("x–τ interaction plane (cf. thesis Figs. 5.2, 5.5)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
