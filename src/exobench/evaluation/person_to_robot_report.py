"""`person_to_robot_report`: the person's figures beside the robot's, on the person's time.

The robot does not move on the person's clock: the device drives it along the path, and the
retargeting slowed the motion. Each robot sample is put back on the person's time through the
path: the path parameter ``x`` → the sample of the lift–hold–lower sequence → the retargeted
frame it came from (`lift_hold_lower_frames`) → the person's time (the frame's time over the
retargeting's ``time_scale``). The hold, which no frame of the trial gives, is left out.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.io.timeseries import read_timeseries_csv
from exobench.motion.recorded_motion import RecordedMotionConfig, lift_hold_lower_frames
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig

FloatArray = NDArray[np.float64]


def person_time_of_path(
    trajectory: JointTrajectory,
    config: RecordedMotionConfig,
    x: FloatArray,
    time_scale: float,
    robot: RobotModel | None = None,
) -> FloatArray:
    """The person's time [s] of path parameters ``x`` (NaN in the hold).

    Args:
        trajectory: The retargeted trajectory (`exobench retarget`'s ``trajectory.csv``).
        config: How it was made into the sequence.
        x: Path parameters [-].
        time_scale: How much slower the retargeted trajectory is than the person [-].
        robot: The robot it was retargeted to (JVRC-1 when omitted).
    """
    robot = robot if robot is not None else RobotConfig().load(False, 0.0)
    sequence, frames = lift_hold_lower_frames(robot, trajectory, config)
    position = np.clip(x, 0.0, 1.0) * (sequence.times_s.size - 1)
    below = np.floor(position).astype(int)
    above = np.minimum(below + 1, frames.size - 1)
    weight = position - below
    # On a sample, that sample's frame (its neighbour may be in the hold, NaN).
    between = (1.0 - weight) * frames[below] + weight * frames[above]
    frame = np.where(weight > 1e-9, between, frames[below])
    index = np.arange(trajectory.times_s.size, dtype=float)
    seconds = np.interp(frame, index, trajectory.times_s) / time_scale
    return np.where(np.isfinite(frame), seconds, np.nan)


def person_to_robot_report(
    folder: Path,
    trial: str,
    human: dict[str, Any],
    retargeted: dict[str, Any],
    robot: dict[str, Any],
    model: RobotModel | None = None,
) -> dict[str, Any]:
    """Draw ``person_and_robot.png`` and return the chain's summary.

    Args:
        folder: The chain's run directory (``human/``, ``retarget/``, ``robot/`` in it).
        trial: The trial.
        human: The human analysis's summary.
        retargeted: The retargeting's summary.
        robot: The evaluation's summary.
        model: The robot (JVRC-1 when omitted).
    """
    model = model if model is not None else RobotConfig().load(False, 0.0)
    condition = robot["condition_names"][0]
    person = human["trials"][trial]
    waist = (robot[condition].get("assist") or {}).get("waist") or {}
    summary: dict[str, Any] = {
        "trial": trial,
        "human": {
            "device_share_mean": person.get("device_share_mean"),
            "own_torque_ratio_mean": person.get("ratio_mean"),
            "lumbar_moment_peak_Nm": person.get("tau_dyn_peak_Nm"),
            "own_torque_rms_error_pct": person.get("own_torque_rms_error_pct"),
        },
        "retarget": {
            key: retargeted[key]
            for key in ("verdict", "marker_rms_m", "time_scale", "frames_per_s", "torque_ratio_max")
        },
        "robot": {
            "verdict": robot[condition]["verdict"],
            "load_kg": robot[condition]["load_kg_per_wrist"] * 2,
            "waist_assist_mean_Nm": waist.get("mean_Nm"),
            "waist_assist_peak_Nm": waist.get("peak_Nm"),
            "waist_truth_rms_error_pct": waist.get("truth_rms_error_pct"),
            "waist_truth_peak_error_pct": waist.get("truth_peak_error_pct"),
            "replay_max_error_deg": robot[condition].get("replay_max_error_deg"),
        },
    }
    verdicts = (summary["retarget"]["verdict"], summary["robot"]["verdict"])
    summary["verdict"] = (
        "ok" if all(v == "ok" for v in verdicts) else "; ".join(v for v in verdicts if v != "ok")
    )
    _plot(folder, trial, condition, retargeted["time_scale"], summary, model)
    return summary


def _column(path: Path, name: str) -> FloatArray:
    columns, values = read_timeseries_csv(path)
    return np.asarray(values[:, columns.index(name)], dtype=float)


def _plot(
    folder: Path,
    trial: str,
    condition: str,
    time_scale: float,
    summary: dict[str, Any],
    robot: RobotModel,
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = folder / "human" / "trials" / f"{trial}.csv"
    t_person = _column(table, "time_s")
    t_person = t_person - t_person[0]
    needed, own = _column(table, "tauDyn_Nm"), _column(table, "tauJoint_Nm")
    runs = folder / "robot" / "conditions" / condition
    x = _column(runs / "controller.csv", "x")
    waist = robot.description.waist_pitch_joint or ""
    assist = _column(runs / "assist.csv", f"assist_{waist}_Nm")
    truth = _column(runs / "device_truth.csv", f"device_tau_{waist}_Nm")
    trajectory = JointTrajectory.load(folder / "retarget" / "trajectory.csv")
    on_person = person_time_of_path(
        trajectory, RecordedMotionConfig(trajectory=Path()), x, time_scale, robot
    )
    n = min(on_person.size, assist.size, truth.size)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    top.plot(t_person, needed, label="lumbar moment needed (inverse dynamics)")
    top.plot(t_person, own, label="the person's own torque (EMG)")
    top.plot(t_person, needed - own, label="the device's share")
    top.set_ylabel("person, L5/S1 [N·m]\n(+ = extension)")
    top.set_title(f"{trial}: the person and the robot on the person's time")
    top.legend(fontsize=8)
    top.grid(alpha=0.3)
    # The robot's waist (pitch axis +y): extension is negative; drawn as extension positive
    # beside the person.
    bottom.plot(on_person[:n], -assist[:n], ".", ms=2, label="robot: extracted assist (step 2 − 1)")
    bottom.plot(on_person[:n], -truth[:n], ".", ms=2, label="robot: the device's torque (truth)")
    robot = summary["robot"]
    error = robot["waist_truth_rms_error_pct"]
    note = f"verdict {robot['verdict']}" + (f", {error:.1f} % RMS vs truth" if error else "")
    bottom.set_title(note, fontsize=9)
    bottom.set_ylabel(f"robot, {waist} [N·m]\n(+ = extension)")
    bottom.set_xlabel("the person's time [s] (the robot's hold left out)")
    bottom.legend(fontsize=8, markerscale=4)
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "person_and_robot.png", dpi=110)
    plt.close(fig)
