"""`replay_measured_angles`: step 2 reaches step 1's measured joint angles, not only commands them.

METHOD.md Chapter 6.5: a position servo under load sits ``τ/kp`` off its target, and without the
device the load is larger, so a plain replay of step 1's encoders lags them by the assist over
``kp`` (1.2° at the waist through the 4 kg lift) and its ringing enters the subtraction. So the
replay commands step 1's angles plus the servo's own offset under the torque it will give,

    u_j[k] = θ₁[k + 1] + τ_ff,j[k + 1] / kp,

one control period ahead (a command given at period ``k`` is reached at period ``k + 1``). The
first replay feeds step 1's measured torques forward, ``τ_ff,1 = τ₁`` (low-passed at 20 Hz, so
that step 1's sensor noise is not fed into step 2: with it, 1 N·m of torque noise spread the
assist by twice the √2 σ of two independent samples). Each correction feeds forward what the
last replay needed, estimated from what it measured:

- **Upper body** (the joints that carry no sole: waist, arms, neck). Replay ``j`` took
  ``τ_j`` to move along ``θ_j``; to move along ``θ₁`` instead it needs, to first order,
  ``τ_j + M_u (θ̈₁ − θ̈_j)``: ``M_u`` is the joint-space mass matrix of these joints with the
  base held (a tree rooted at the pelvis), armature on its diagonal. The inertial term is
  exactly the servo's ringing with its sign turned (the ringing torque is what accelerates the
  gap), so the sum is smooth and only a 5 Hz zero-phase low-pass is needed
  (``inertial_cutoff_hz``): ``τ_ff,j+1 = τ₁ + LP₅(τ_j − τ₁ + M_u ë_j)``.
- **Legs** (the joints that carry a sole): their chains are closed by the floor, so no
  joint-space inertia describes them; they keep ``τ_ff,j+1 = τ₁ + LP₁(τ_j − τ₁)``, whose 1 Hz
  cutoff (``cutoff_hz``) keeps the ringing out (at 2 Hz the legs' corrections diverge).

The replay whose largest gap over all joints is the smallest is kept (the corrections are a
fixed-point iteration that need not improve at every step), among those that did not fall
(a fall includes a joint held at its torque limit for 0.25 s) and, before those, that never
reached a motor's limit (there the replay did not get the torque the motion needed, and the
subtraction is not the assist). Where the device-less robot needs more than a motor gives, a
correction only winds up, so the torques fed forward are clipped at the limits. Measured on
the demo (`exobench demo`'s two conditions, this machine), gap = largest ``|θ₁ − θ₂|`` at the
waist:

| replay | 4 kg gap | 6 kg gap |
| --- | --- | --- |
| plain, ``u = θ₁`` | 1.97° | — |
| ``τ₁`` fed forward | 1.79° | — |
| + 1 correction, every joint ``LP₁(τ_j − τ₁)`` (before) | 0.19° | 0.22° |
| + 1 correction, upper body with ``M_u ë`` at 5 Hz | 0.050° | 0.090° |
| + 2 corrections (default) | 0.031° | 0.074° (see below) |
| + 2 corrections, ``M_u ë`` at 3 Hz | 0.075° | — |
| + 3 corrections, incremental from the third | — | 0.09–0.11° |
| every joint with ``M ë`` (legs too), 5 Hz | diverges (0.5°) | — |
| the hips' pitch with the upper body, 5 Hz | 0.059° | 0.17° |
| the upper body's rows of the whole ``M``, the base's acceleration too | 0.048° | 0.060° |
| the legs' inertia rooted at the soles, 5 Hz | — | 0.073° (each leg its own sole: 0.15°) |
| learning from the gap, ``u += θ₁ − θ`` (no model) | 0.5–5.6° | — |

At 6 kg the device-less robot cannot follow step 1 exactly: at the valve's opening it would need
103 N·m at the waist (step 1's torque plus the device's, 0.2 s above the motor's 100 N·m), so
step 2's waist saturates there and the gap is what the motor leaves (0.047° to 0.074°, moving
with round-off: a lift differing by 3e-9 rad gave either).
Only the servos' gains, the rotors' armature and the robot's model are used, which a robot
knows; no model of the device.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.signal import butter, filtfilt

from exobench.control.servo import TrajectoryPlaybackController
from exobench.experiments.scenario import FixedPlan, Scenario, ScenarioRun, run_scenario
from exobench.experiments.sensor_table import sensor_columns
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.dynamics import frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.model import RobotModel
from exobench.sim.scene import servo_gains

FloatArray = NDArray[np.float64]

_SATURATED = 0.999
"""Share of a joint's effort limit at which its servo counts as saturated [-]."""


@dataclass(frozen=True)
class ReplayResult:
    """The replay kept and how closely it reached step 1.

    Attributes:
        run: The kept replay's run (the closest that neither fell nor saturated a motor).
        max_error_rad: Largest ``|θ₁ − θ₂|`` over the kept replay, per joint (robot order)
            [rad].
        replays: How many replays were run.
        kept: Which replay was kept (1: the first) [-].
    """

    run: ScenarioRun
    max_error_rad: FloatArray
    replays: int
    kept: int = 1


def upper_body_joints(robot: RobotModel) -> NDArray[np.bool_]:
    """Which joints (robot order) carry no sole: their chains end in the air, not on the floor."""
    model = robot.pinocchio
    legs: set[int] = set()
    for sole in robot.soles.values():
        legs.update(
            int(j) for j in model.supports[model.frames[robot.frame_id(sole.frame)].parentJoint]
        )
    first = model.njoints - robot.n_joints
    return np.array([first + k not in legs for k in range(robot.n_joints)])


def upper_body_inertia(
    robot: RobotModel, angles: FloatArray, joints: NDArray[np.bool_], armature: FloatArray
) -> FloatArray:
    """The joint-space mass matrix of ``joints`` with the base held, at each sample.

    Args:
        robot: The robot model.
        angles: (samples x joints) joint angles [rad].
        joints: Which joints (robot order).
        armature: Each joint's rotor inertia, added on the diagonal [kg·m²].

    Returns:
        (samples x n x n) the block of ``joints`` [kg·m²].
    """
    model, data = robot.pinocchio, robot.create_data()
    rows = robot.base_dofs + np.flatnonzero(joints)
    configurations = np.tile(robot.configuration(angles[0]), (len(angles), 1))
    configurations[:, model.nq - robot.n_joints :] = angles
    # CRBA fills the upper triangle only; the block of increasing rows keeps it there, and is
    # mirrored as `mass_matrix` mirrors the whole (the same doubles, a fraction of the work).
    index = np.ix_(rows, rows)
    upper = np.empty((len(angles), rows.size, rows.size))
    for k, q in enumerate(configurations):
        upper[k] = pin.crba(model, data, q)[index]
    block = np.triu(upper) + np.swapaxes(np.triu(upper, 1), 1, 2)
    return np.asarray(block + np.diag(armature[joints]), dtype=float)


def replay_measured_angles(
    scenario: Scenario[Any],
    measured: FloatArray,
    corrections: int,
    label: str,
    show_progress: bool = True,
    cutoff_hz: float = 1.0,
    noise_stream: tuple[int, ...] = (2,),
    feedforward_cutoff_hz: float = 20.0,
    inertial_cutoff_hz: float = 5.0,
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
        cutoff_hz: Low-pass cutoff of the legs' corrections [Hz].
        feedforward_cutoff_hz: Low-pass cutoff of step 1's torques fed forward [Hz].
        inertial_cutoff_hz: Low-pass cutoff of the upper body's corrections, their inertial
            term included [Hz].
        noise_stream: Sensor-noise stream key of step 2; replay ``j`` runs on ``(*key, j)``, so
            no two replays, and no replay and step 1, share a noise sample.

    Returns:
        The replay kept (see the module) and its error.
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

    period = float(times[1] - times[0])
    rate_hz = 1.0 / period
    # Step 1's torques as measured carry its sensor noise; fed forward as they are, the servos
    # would reproduce it as torque in step 2, and the steps' noise would no longer be
    # independent. Low-passed above what the motion contains, they carry the motion only.
    b, a = butter(2, min(feedforward_cutoff_hz / (0.5 * rate_hz), 0.99))
    pad = min(9, times.size - 1)  # filtfilt's default, or what a very short run allows
    first = filtfilt(b, a, measured[:, torques], axis=0, padlen=pad)
    effort = robot.joint_effort_limits()

    def ranked(run: ScenarioRun, taken: FloatArray, gaps: FloatArray) -> tuple[bool, bool, float]:
        # A replay that fell (a joint held at its torque limit included) ranks after every
        # other, and one that reached a motor's limit at all after those that did not: there
        # it did not get the torque the motion needed.
        saturated = bool(np.any(np.abs(taken) >= _SATURATED * effort))
        return (run.fall().fell, saturated, float(gaps.max()))

    result, series = replay(first, 1)
    gaps = np.abs(target - series[:, angles]).max(axis=0)
    kept = (ranked(result, series[:, torques], gaps), gaps, result, 1)
    if total > 1:
        upper = upper_body_joints(robot)
        dynamics = [scenario.sim.joints.of(n) for n in names]
        armature = np.array([d.armature_kgm2 for d in dynamics])
        inertia = upper_body_inertia(robot, target, upper, armature)
        slow = butter(2, cutoff_hz / (0.5 * rate_hz))
        fast = butter(2, min(inertial_cutoff_hz / (0.5 * rate_hz), 0.99))
    for number in range(2, total + 1):
        taken = series[:, torques] - first
        needed = filtfilt(*slow, taken, axis=0, padlen=pad)
        # The upper body: what replay j took, plus the inertial torque of its gap (the gap
        # smoothed before it is differentiated twice).
        gap = filtfilt(*fast, target[:, upper] - series[:, angles][:, upper], axis=0, padlen=pad)
        acceleration = np.gradient(np.gradient(gap, period, axis=0), period, axis=0)
        inertial = np.einsum("tij,tj->ti", inertia, acceleration)
        needed[:, upper] = filtfilt(*fast, taken[:, upper] + inertial, axis=0, padlen=pad)
        # Beyond the motors' limits a correction cannot be given, only wound up.
        result, series = replay(np.clip(first + needed, -effort, effort), number)
        gaps = np.abs(target - series[:, angles]).max(axis=0)
        rank = ranked(result, series[:, torques], gaps)
        if rank < kept[0]:
            kept = (rank, gaps, result, number)
    return ReplayResult(kept[2], kept[1], total, kept[3])
