"""`replay_measured_angles`: step 2 reaches step 1's measured joint angles, not only commands them.

METHOD.md Chapter 6.5: a position servo under load sits ``τ/kp`` off its target, and without the
device the load is larger, so a plain replay of step 1's encoders lags them by the assist over
``kp`` (1.2° at the waist through the 4 kg lift) and its ringing enters the subtraction. So the
replay commands step 1's angles plus the servo's own offset under the torque it will give,

    u_j[k] = θ₁[k + 1] + τ_ff,j[k + 1] / kp,

one control period ahead (a command given at period ``k`` is reached at period ``k + 1``). The
first replay feeds step 1's measured torques forward, ``τ_ff,1 = τ₁`` (low-passed at 20 Hz, so
that step 1's sensor noise is not fed into step 2: with it, 1 N·m of torque noise spread the
assist by twice the √2 σ of two independent samples); each correction adds what
the last replay needed beyond them, low-passed, ``τ_ff,j+1 = τ₁ + LP(τ_j − τ₁)``: the difference is
the device's smooth assist plus the servo's ringing, and fed back unfiltered the ringing grows
from replay to replay. Measured on the demo's 4 kg condition (`exobench evaluate`, this machine):

| replay | waist extraction vs truth (RMS / peak) | largest waist angle error |
| --- | --- | --- |
| plain, `u = θ₁` | 1.34 % / — | 1.97° |
| `τ₁` fed forward | 0.50 % / 1.21 % | 1.79° |
| + 1 correction, 1 Hz | 0.33 % / 1.25 % | 0.19° |
| + 1 correction, 2 Hz | 0.77 % / 3.56 % | 0.09° |
| + 3 corrections, 2 Hz | 7.35 % / 8.98 % | 0.48° |
| learning from the angle error, ``u += θ₁ − θ`` | 6–14 % | 0.5–5.6° |

Only the servos' own gains are used, which a robot knows; no model of the device.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.signal import butter, filtfilt

from exobench.control.servo import TrajectoryPlaybackController
from exobench.experiments.scenario import FixedPlan, Scenario, ScenarioRun, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.dynamics import frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.sim.scene import servo_gains

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ReplayResult:
    """The last replay and how closely it reached step 1.

    Attributes:
        run: The last replay's run.
        max_error_rad: Largest ``|θ₁ − θ₂|`` over the replay, per joint (robot order) [rad].
        replays: How many replays were run.
    """

    run: ScenarioRun
    max_error_rad: FloatArray
    replays: int


def replay_measured_angles(
    scenario: Scenario[Any],
    measured: FloatArray,
    corrections: int,
    label: str,
    show_progress: bool = True,
    cutoff_hz: float = 1.0,
    noise_stream: tuple[int, ...] = (2,),
    feedforward_cutoff_hz: float = 20.0,
) -> ReplayResult:
    """Replay step 1's measured angles on the device-less robot until it reaches them.

    Args:
        scenario: Step 1's scenario: step 2 is its world without the devices, its start
            posture's right sole kept.
        measured: Step 1's sensor table (`sensor_columns`), one row per control period.
        corrections: Replays after the first, each correcting the torques fed forward by what
            the last one needed (0: one replay with step 1's torques fed forward).
        label: Progress label.
        show_progress: Show progress bars.
        cutoff_hz: Low-pass cutoff of the corrections [Hz].
        feedforward_cutoff_hz: Low-pass cutoff of step 1's torques fed forward [Hz].
        noise_stream: Sensor-noise stream key of step 2; replay ``j`` runs on ``(*key, j)``, so
            no two replays, and no replay and step 1, share a noise sample.

    Returns:
        The last replay and its error.
    """
    robot = scenario.robot
    names = robot.joint_names
    columns = sensor_columns(robot)
    angles = [columns.index(f"jointAngles_{n}_rad") for n in names]
    torques = [columns.index(f"jointTorques_{n}_Nm") for n in names]
    times = measured[:, 0]
    target = measured[:, angles]
    kp = np.array([servo_gains(robot, scenario.sim, n).kp_Nm_per_rad for n in names])
    sole = frame_placement(robot, robot.create_data(), scenario.plan.initial_q, "right_sole")
    total = corrections + 1

    def replay(torque: FloatArray, number: int) -> tuple[ScenarioRun, FloatArray]:
        reached = target + torque / kp
        # A command is reached one period later; the last is held.
        command = np.vstack([reached[1:], reached[-1:]])
        trajectory = JointTrajectory(times, names, command)
        playback = TrajectoryPlaybackController(trajectory, names, command[0])
        # The start settles on the first command, so that the servos hold the robot where step 1
        # started (the settling sags it by the torque, as the command anticipates).
        start = configuration_with_foot_fixed(robot, command[0], "right_sole", sole)
        world = replace(
            scenario.without_devices(playback),
            plan=FixedPlan(start, playback),
            noise_stream=(*noise_stream, number),
        )
        tag = f"{label} {number}/{total}" if total > 1 else label
        result = run_scenario(world, steps=times.size - 1, label=tag, show_progress=show_progress)
        return result, result.series

    rate_hz = 1.0 / float(times[1] - times[0])
    # Step 1's torques as measured carry its sensor noise; fed forward as they are, the servos
    # would reproduce it as torque in step 2, and the steps' noise would no longer be
    # independent. Low-passed above what the motion contains, they carry the motion only.
    b, a = butter(2, min(feedforward_cutoff_hz / (0.5 * rate_hz), 0.99))
    pad = min(9, times.size - 1)  # filtfilt's default, or what a very short run allows
    first = filtfilt(b, a, measured[:, torques], axis=0, padlen=pad)
    result, series = replay(first, 1)
    b, a = butter(2, cutoff_hz / (0.5 * rate_hz))
    for number in range(2, total + 1):
        needed = filtfilt(b, a, series[:, torques] - first, axis=0, padlen=pad)
        result, series = replay(first + needed, number)
    error = np.abs(target - series[:, angles]).max(axis=0)
    return ReplayResult(result, error, total)
