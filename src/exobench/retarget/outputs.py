"""What `exobench retarget` writes: the trajectory, the figures of the fit, and its summary."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from exobench.io.run_directory import write_json
from exobench.retarget.motion_quality import zmp_margins
from exobench.retarget.retargeting import RetargetResult
from exobench.robot.model import RobotModel

# Lines drawn between the Plug-in-Gait-like markers in the person's stick figure.
PERSON_LINES = (
    ("C7", "T10"), ("CLAV", "STRN"), ("C7", "CLAV"),
    ("RASI", "LASI"), ("RPSI", "LPSI"), ("RASI", "RPSI"), ("LASI", "LPSI"),
    ("RSHO", "RELB"), ("RELB", "RWRA"), ("RWRA", "RFIN"),
    ("LSHO", "LELB"), ("LELB", "LWRA"), ("LWRA", "LFIN"),
    ("RASI", "RKNE"), ("RKNE", "RANK"), ("RANK", "RHEE"), ("RHEE", "RTOE"), ("RANK", "RTOE"),
    ("LASI", "LKNE"), ("LKNE", "LANK"), ("LANK", "LHEE"), ("LHEE", "LTOE"), ("LANK", "LTOE"),
    ("RSHO", "LSHO"), ("RFHD", "RBHD"), ("LFHD", "LBHD"),
)  # fmt: skip


def retarget_summary(
    result: RetargetResult, robot: RobotModel, source: dict[str, Any]
) -> dict[str, Any]:
    """The figures of a retargeting (``summary.json``)."""
    quality, identification = result.quality, result.identification
    residuals = identification.fit.residuals_m
    per_marker = np.sqrt(np.nanmean(residuals**2, axis=0))
    return {
        "source": source,
        "robot": robot.description.name,
        "point_masses_kg": {m.name: m.mass_kg for m in robot.point_masses},
        "frames": quality.frames,
        "rate_hz": result.rate_hz,
        "frames_per_s": source.get("frames_per_s"),
        "marker_rms_m": identification.marker_rms_m,
        "marker_max_m": float(np.nanmax(residuals)),
        "marker_rms_by_name_m": dict(zip(result.marker_names, per_marker.tolist(), strict=True)),
        "morphing": {
            "scales": identification.morphing.scales,
            "offsets_m": {k: v.tolist() for k, v in identification.morphing.offsets_m.items()},
        },
        "limit_violations": quality.limit_violations,
        "velocity_violations": quality.velocity_violations,
        "torque_ratio_max": quality.torque_ratio_max,
        "torque_joint": quality.torque_joint,
        "com_margin_min_m": quality.com_margin_min_m,
        "zmp_margin_min_m": quality.zmp_margin_min_m,
        "zmp_margin_min_at_recorded_pace_m": result.quality_at_recorded_pace.zmp_margin_min_m,
        "time_scale": result.time_scale,
        "foot_slip_max_m": quality.foot_slip_max_m,
        "foot_penetration_max_m": quality.foot_penetration_max_m,
        "self_collision_min_m": quality.self_collision_min_m,
        "self_collision_closest_links": list(quality.closest_links),
        "worst_frames": quality.worst_frame,
        "verdict": result.verdict,
    }


def _robot_points(robot: RobotModel, q: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int]]]:
    model, data = robot.pinocchio, robot.create_data()
    pin.forwardKinematics(model, data, q)
    points = np.array([data.oMi[j].translation for j in range(1, model.njoints)])
    lines = [(j - 1, int(model.parents[j]) - 1) for j in range(2, model.njoints)]
    return points, [(a, b) for a, b in lines if b >= 0]


def plot_person_and_robot(
    path: Path, result: RetargetResult, robot: RobotModel, instants: int = 5
) -> None:
    """The person's markers and the robot side by side, seen from the right, at a few instants."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frames = np.linspace(0, result.quality.frames - 1, instants).round().astype(int)
    fig, axes = plt.subplots(2, instants, figsize=(2.6 * instants, 6.4), sharex=True, sharey=True)
    names = result.marker_names
    for col, frame in enumerate(frames):
        person = result.markers_m[frame]
        ax = axes[0, col]
        for a, b in PERSON_LINES:
            if a in names and b in names:
                pa, pb = person[names.index(a)], person[names.index(b)]
                ax.plot([pa[0], pb[0]], [pa[2], pb[2]], color="tab:blue", lw=1.2)
        ax.plot(person[:, 0], person[:, 2], ".", color="tab:blue", ms=3)
        ax.set_title(f"t = {frame / result.rate_hz:.2f} s", fontsize=9)
        points, lines = _robot_points(robot, result.motion.q[frame])
        ax = axes[1, col]
        for i, j in lines:
            ax.plot(
                [points[i, 0], points[j, 0]],
                [points[i, 2], points[j, 2]],
                color="tab:orange",
                lw=1.5,
            )
        ax.plot(points[:, 0], points[:, 2], ".", color="k", ms=2)
        for row in (0, 1):
            axes[row, col].axhline(0.0, color="0.5", lw=0.8)
            axes[row, col].set_aspect("equal")
    axes[0, 0].set_ylabel("person (markers)\nheight [m]")
    axes[1, 0].set_ylabel(f"{robot.description.name}\nheight [m]")
    for col in range(instants):
        axes[1, col].set_xlabel("forward [m]")
    fig.suptitle(
        f"retargeted: marker RMS {1000 * result.identification.marker_rms_m:.1f} mm; "
        f"{result.verdict}",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_balance(path: Path, result: RetargetResult) -> None:
    """The CoM and the ZMP inside the support polygon, and their margins over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    quality, polygon = result.quality, result.motion.polygon
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 8.0))
    outline = np.vstack([polygon.vertices, polygon.vertices[:1]])
    top.plot(outline[:, 0], outline[:, 1], color="k", lw=1.2, label="support polygon")
    top.plot(quality.com_m[:, 0], quality.com_m[:, 1], color="tab:green", label="CoM")
    top.plot(quality.zmp_m[:, 0], quality.zmp_m[:, 1], color="tab:red", lw=0.8, label="ZMP (model)")
    top.set_aspect("equal")
    top.set_xlabel("x forward [m]")
    top.set_ylabel("y left [m]")
    top.legend(loc="upper right", fontsize=8)
    top.set_title(f"balance at {result.time_scale:g}× the person's duration")
    times = np.arange(quality.frames) / result.rate_hz * result.time_scale
    com = [polygon.margin(c) for c in quality.com_m]
    zmp = zmp_margins(quality.zmp_m, polygon)
    bottom.plot(times, 100 * np.asarray(com), color="tab:green", label="CoM margin")
    bottom.plot(times, 100 * np.asarray(zmp), color="tab:red", lw=0.8, label="ZMP margin")
    bottom.axhline(0.0, color="k", lw=0.8)
    bottom.set_xlabel("time [s]")
    bottom.set_ylabel("distance inside the polygon [cm]")
    bottom.legend(loc="lower right", fontsize=8)
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_retarget(
    folder: Path, result: RetargetResult, robot: RobotModel, source: dict[str, Any]
) -> dict[str, Any]:
    """``trajectory.csv``, ``summary.json``, ``person_and_robot.png`` and ``balance.png``."""
    result.trajectory.save(folder / "trajectory.csv")
    summary = retarget_summary(result, robot, source)
    plot_person_and_robot(folder / "person_and_robot.png", result, robot)
    plot_balance(folder / "balance.png", result)
    write_json(folder / "summary.json", summary)
    return summary
