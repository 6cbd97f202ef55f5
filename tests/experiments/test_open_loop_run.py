"""A playback runs through `run_open_loop`: the control loop's run, bit for bit, played at once."""

from __future__ import annotations

import numpy as np
import pytest

from exobench.control.posture_hold import PostureHoldController
from exobench.control.servo import TrajectoryPlaybackController
from exobench.experiments.fall_monitor import FallMonitor
from exobench.experiments.hold import hold_scenario
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.recorder import Recorder
from exobench.experiments.scenario import FixedPlan, Scenario, run_scenario
from exobench.experiments.sensor_table import sensors_from_row
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import NoiseConfig, SimConfig, TorqueSensingConfig

SENSING = SimConfig(
    noise=NoiseConfig(encoder_rad=1e-4, joint_torque_Nm=1.0, force_N=1.0, accelerometer_m_s2=0.05),
    torque_sensing=TorqueSensingConfig(bias_Nm=0.2, quantization_Nm=0.01),
)


class Counter(Recorder):
    """A recorder that only counts: its presence keeps the run in the control loop."""

    def __init__(self) -> None:
        self.after = 0

    def after_command(self, k, sensors, controller):
        self.after += 1


def _playback_replay(duration_s: float) -> Scenario[FixedPlan]:
    """The hold's world without its device, the servos playing a squat-like sway."""
    scenario = hold_scenario(HoldConfig(duration_s=duration_s, sim=SENSING, snapshot=False))
    robot = scenario.robot
    held = scenario.plan.initial_q[robot.nq - robot.n_joints :]
    times = np.linspace(0.0, duration_s, 40)
    sway = held + 0.03 * np.sin(2.0 * np.pi * times / duration_s)[:, None]
    playback = TrajectoryPlaybackController(
        JointTrajectory(times, robot.joint_names, sway), robot.joint_names, held, start_time_s=0.1
    )
    return scenario.without_devices(playback)


def test_a_playback_is_played_at_once_with_the_loops_readings_truth_and_verdict():
    scenario = _playback_replay(1.2)
    counter = Counter()
    looped = run_scenario(scenario, (counter,), show_progress=False)
    played = run_scenario(scenario, show_progress=False)
    assert counter.after == scenario.steps  # the loop ran, period by period
    assert played.series.shape == (scenario.steps + 1, looped.series.shape[1])
    np.testing.assert_array_equal(played.series, looped.series)
    np.testing.assert_array_equal(played.truth, looped.truth)
    assert played.fall() == looped.fall() and not played.fall().fell
    assert len(played.timing.step_us) == scenario.steps


def _toppling(lean_rad: float) -> Scenario[FixedPlan]:
    def plan(robot):
        posture = solve_standing_posture(robot)
        target = posture.joint_positions.copy()
        for side in ("R", "L"):
            target[robot.joint_index(f"{side}_ANKLE_P")] -= lean_rad
        return FixedPlan(posture.q, PostureHoldController(target))

    return Scenario.assemble(RobotConfig(), SENSING, 0.0, None, 3.0, plan)


def _saturated(table, robot):
    """A joint read at its torque limit for 0.5 s, then released, then held again."""
    column = 1 + 2 * robot.n_joints + robot.joint_index("WAIST_P")
    limit = robot.joint_effort_limits()[robot.joint_index("WAIST_P")]
    table[100:200, column] = -limit
    table[260:, column] = limit


def _unloaded(table, robot):
    """The soles read nothing from 1 s on."""
    for side in robot.soles:
        at = 1 + 3 * robot.n_joints + 6 * list(robot.soles).index(side) + 2
        table[200:, at] = 0.0


@pytest.mark.parametrize(
    ("lean_rad", "tamper"),
    [(0.0, None), (0.5, None), (0.0, _saturated), (0.0, _unloaded)],
    ids=["standing", "toppling", "torque-at-limit", "soles-unloaded"],
)
def test_the_fall_monitor_on_a_table_is_the_monitor_reading_by_reading(lean_rad, tamper):
    scenario = _toppling(lean_rad)
    robot = scenario.robot
    table = run_scenario(scenario, show_progress=False).series.copy()
    if tamper is not None:
        tamper(table, robot)
    by_reading, by_table = FallMonitor(robot), FallMonitor(robot)
    first = sensors_from_row(robot, table[0])
    by_reading.start(first, scenario.controller)
    by_table.start(first, scenario.controller)
    for k, row in enumerate(table[1:]):
        by_reading.after_command(k, sensors_from_row(robot, row), scenario.controller)
    by_table.take_rows(table[1:])
    assert by_table.verdict == by_reading.verdict
    fell = by_table.verdict
    assert fell.fell is (lean_rad > 0 or tamper is not None)
    if tamper is _saturated:
        assert "WAIST_P" in fell.reason
    if tamper is _unloaded:
        assert "soles carried" in fell.reason
