"""Step 3's numbers: phases, assist per phase and joint, accuracy against the ground truth."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.ndimage import gaussian_filter1d

from exobench.evaluation.condition_facts import ConditionFacts
from exobench.io.timeseries import read_timeseries_csv
from exobench.motion.phases import find_phases
from exobench.robot.model import RobotModel


@dataclass(frozen=True)
class ConditionTables:
    """The tables of one condition's folder.

    Attributes:
        with_device: Step-1 sensor readings.
        without_device: Step-2 sensor readings.
        sensor_columns: Their column names.
        assist: Time and assist per joint.
        truth: Time and the device's generalized force per joint (step 1).
        controller: Time, x, ẋ, τ̂_ast, f(x).
        reference: x and f_trg(x).
    """

    with_device: np.ndarray
    without_device: np.ndarray
    sensor_columns: list[str]
    assist: np.ndarray
    truth: np.ndarray
    controller: np.ndarray
    reference: np.ndarray

    @classmethod
    def read(cls, folder: Path) -> ConditionTables:
        """Read a condition folder written by `run_condition`."""
        columns, with_device = read_timeseries_csv(folder / "with_device.csv")
        return cls(
            with_device=with_device,
            without_device=read_timeseries_csv(folder / "without_device.csv")[1],
            sensor_columns=columns,
            assist=read_timeseries_csv(folder / "assist.csv")[1],
            truth=read_timeseries_csv(folder / "device_truth.csv")[1],
            controller=read_timeseries_csv(folder / "controller.csv")[1],
            reference=read_timeseries_csv(folder / "reference.csv")[1],
        )

    def torque(self, table: np.ndarray, joint: str) -> np.ndarray:
        """One joint's torque column of a sensor table."""
        return table[:, self.sensor_columns.index(f"jointTorques_{joint}_Nm")]


def key_joints(robot: RobotModel) -> dict[str, str]:
    """The joints reported by name: waist, both hips, both knees."""
    keys = {"waist": robot.description.waist_pitch_joint or ""}
    for side, leg in robot.description.legs.items():
        keys[f"hip_{side}"] = leg.hip
        keys[f"knee_{side}"] = leg.knee
    return {k: v for k, v in keys.items() if v}


PEAK_LOWPASS_HZ = 5.0
"""Half-power frequency of the smoothing the peaks are taken through [Hz].

A peak read off the raw samples is the largest of thousands of noisy readings: with 1 N·m of
torque noise in each step it picks up 4 to 5 N·m of noise (3.5 σ of the two steps' difference),
5 % of the demo's peak. The device's assist changes far slower (the valve's fill and vent time
constants are 0.4 and 0.6 s; the motion lies below 1 Hz), so the peaks of extracted and true
assist alike are taken from both through the same zero-phase Gaussian smoothing, half power at
5 Hz; a Gaussian never overshoots, so a smoothed peak is never larger than the signal's. Means
and RMS errors use the raw samples.
"""


def lowpass_for_peaks(time_s: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``values`` (samples first) smoothed for their peaks (`PEAK_LOWPASS_HZ`)."""
    if time_s.size < 3:
        return values
    period = float(np.median(np.diff(time_s)))
    # |H(f)| = exp(−(2π f σ)² / 2) is 1/√2 at f = √(ln 2) / (2π σ).
    sigma_samples = np.sqrt(np.log(2.0)) / (2.0 * np.pi * PEAK_LOWPASS_HZ * period)
    smooth: np.ndarray = gaussian_filter1d(values, sigma_samples, axis=0, mode="nearest")
    return smooth


def _signed_peak(values: np.ndarray) -> float:
    return float(values[np.argmax(np.abs(values))]) if values.size else float("nan")


@dataclass(frozen=True)
class JointAssistStatistics:
    """The assist at one joint over a window, and how far it is from the truth.

    Attributes:
        joint: The joint.
        mean_Nm: Mean extracted assist [N·m].
        peak_Nm: Extracted assist of largest magnitude, signed, low-passed (`PEAK_LOWPASS_HZ`)
            [N·m].
        truth_mean_Nm: Mean of the device's true generalized force on the joint [N·m].
        truth_peak_Nm: Its value of largest magnitude, signed, through the same low-pass
            [N·m].
        truth_rms_error_Nm: RMS of extracted minus true [N·m].
        truth_rms_error_pct: The same as % of the true peak (None where the device barely acts
            on the joint: true peak ≤ 1 N·m).
        truth_peak_error_pct: Difference of the peak magnitudes as % of the true peak (None
            likewise).
        with_device_mean_Nm: Mean motor torque in step 1 [N·m].
        without_device_mean_Nm: Mean motor torque in step 2 [N·m].
    """

    joint: str
    mean_Nm: float
    peak_Nm: float
    truth_mean_Nm: float
    truth_peak_Nm: float
    truth_rms_error_Nm: float
    truth_rms_error_pct: float | None
    truth_peak_error_pct: float | None
    with_device_mean_Nm: float
    without_device_mean_Nm: float


@dataclass(frozen=True)
class ConditionMetrics:
    """Step 3's figures for one condition.

    Attributes:
        phases_s: Start and end of each phase found (lift, hold, lower) [s].
        verdict: ``ok``, or why the assist figures are left out.
        assist: Whole-motion statistics of the key joints (None unless the verdict is ``ok``).
        per_phase: The same per phase.
        replay_difference_rms_deg: RMS of step 2's angles minus step 1's [deg].
        all_joints_peak_assist_Nm: Signed peak assist of every joint [N·m].
    """

    phases_s: dict[str, tuple[float, float]]
    verdict: str
    assist: dict[str, JointAssistStatistics] | None
    per_phase: dict[str, dict[str, JointAssistStatistics]] | None = None
    replay_difference_rms_deg: float | None = None
    all_joints_peak_assist_Nm: dict[str, float] | None = None

    def as_json(self) -> dict[str, Any]:
        """The figures as ``summary.json`` holds them (no detail keys without a valid assist)."""
        data = asdict(self)
        if self.assist is None:
            return {key: data[key] for key in ("phases_s", "verdict", "assist")}
        return data


def joint_statistics(
    tables: ConditionTables, joint: str, index: int, window: np.ndarray
) -> JointAssistStatistics:
    """Mean and peak of the assist over a window, and its error against the truth.

    Args:
        tables: The condition's tables.
        joint: The joint's name.
        index: Its index in the joint vectors (column ``1 + index`` of assist and truth).
        window: Which rows to use (boolean mask over the control periods).

    Returns:
        The statistics.
    """
    assist = tables.assist[window, 1 + index]
    truth = tables.truth[window, 1 + index]
    time_s = tables.assist[:, 0]
    smooth_assist = lowpass_for_peaks(time_s, tables.assist[:, 1 + index])[window]
    smooth_truth = lowpass_for_peaks(time_s, tables.truth[:, 1 + index])[window]
    peak_truth = float(np.abs(smooth_truth).max())
    peak_assist = float(np.abs(smooth_assist).max())
    rms_error = float(np.sqrt(np.mean((assist - truth) ** 2)))
    # A joint the device does not act on (the knees: its straps are above them) has no true
    # peak to take a percentage of; its error is reported in N·m only.
    relative = peak_truth > 1.0
    return JointAssistStatistics(
        joint=joint,
        mean_Nm=float(assist.mean()),
        peak_Nm=_signed_peak(smooth_assist),
        truth_mean_Nm=float(truth.mean()),
        truth_peak_Nm=_signed_peak(smooth_truth),
        truth_rms_error_Nm=rms_error,
        truth_rms_error_pct=100.0 * rms_error / peak_truth if relative else None,
        truth_peak_error_pct=(
            100.0 * abs(peak_assist - peak_truth) / peak_truth if relative else None
        ),
        with_device_mean_Nm=float(tables.torque(tables.with_device, joint)[window].mean()),
        without_device_mean_Nm=float(tables.torque(tables.without_device, joint)[window].mean()),
    )


def condition_metrics(
    robot: RobotModel, tables: ConditionTables, facts: ConditionFacts
) -> ConditionMetrics:
    """Phases, per-phase and whole-motion assist for the key joints, accuracy, a verdict.

    The verdict is ``ok`` only if neither step fell, the robot lifted (left the start and
    reached the lift's end), every number is finite, no device fault was injected and the
    safety monitor never held the tracker; otherwise it says why. The assist figures are left
    out rather than shown as if valid after a fall, a lift not completed or non-finite numbers;
    a fault or a safety stop alone keeps them (they show what the faulty device did).
    """
    times, x = tables.controller[:, 0], tables.controller[:, 1]
    phases = find_phases(times, x, facts.lift_end_x, facts.hold_end_x)
    problems = [f"step 1: robot fell ({facts.step1_fall})"] if facts.step1_fall else []
    if facts.step2_fall:
        problems.append(f"step 2: robot fell ({facts.step2_fall})")
    if "lift" not in phases:
        reached, needed = float(x.max()), facts.lift_end_x
        problems.append(
            f"the device did not lift the robot (x reached {reached:.3f} of {needed:.3f})"
        )
    sample_times = tables.assist[:, 0]
    if phases:
        start = min(p[0] for p in phases.values())
        end = max(p[1] for p in phases.values())
        window = (sample_times >= start) & (sample_times <= end)
    else:
        window = np.zeros(sample_times.size, dtype=bool)
    if not np.all(np.isfinite(tables.assist)):
        problems.append("the extracted torques are not finite")
    # An injected fault and a safety stop are named in the verdict (no run with either is
    # `ok`), but they do not hide the figures: what a faulty device gave is what they show.
    named = [f"fault: {fault}" for fault in facts.faults]
    if facts.safety_stop:
        named.append(f"the safety monitor held the tracker ({facts.safety_stop})")
    verdict = "; ".join([*named, *problems]) if problems or named else "ok"
    if problems or not window.any():
        return ConditionMetrics(phases, verdict, None)
    names = robot.joint_names
    assist = {
        key: joint_statistics(tables, joint, names.index(joint), window)
        for key, joint in key_joints(robot).items()
    }
    per_phase = {
        phase: {
            key: joint_statistics(
                tables, joint, names.index(joint), (sample_times >= t0) & (sample_times <= t1)
            )
            for key, joint in key_joints(robot).items()
        }
        for phase, (t0, t1) in phases.items()
        if np.any((sample_times >= t0) & (sample_times <= t1))
    }
    smooth = lowpass_for_peaks(tables.assist[:, 0], tables.assist)
    # Residual: step 2 does not replay step 1 exactly (servo tracking under other loads).
    angle = [tables.sensor_columns.index(f"jointAngles_{n}_rad") for n in names]
    difference = tables.without_device[window][:, angle] - tables.with_device[window][:, angle]
    return ConditionMetrics(
        phases,
        verdict,
        assist,
        per_phase,
        replay_difference_rms_deg=float(np.degrees(np.sqrt(np.mean(difference**2)))),
        all_joints_peak_assist_Nm={
            name: _signed_peak(smooth[window, 1 + i]) for i, name in enumerate(names)
        },
    )
