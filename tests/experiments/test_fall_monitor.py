"""The fall verdict of a run comes from the sensors; the simulator's truth cross-checks it."""

import numpy as np
import pytest

from exobench.control.posture_hold import PostureHoldController
from exobench.experiments.fall_monitor import FallMonitor
from exobench.experiments.scenario import FixedPlan, Scenario, run_scenario
from exobench.experiments.sensor_table import sensors_from_row
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import NoiseConfig, SimConfig, TorqueSensingConfig

SENSING = SimConfig(
    noise=NoiseConfig(encoder_rad=1e-4, joint_torque_Nm=1.0, force_N=1.0, accelerometer_m_s2=0.05),
    torque_sensing=TorqueSensingConfig(bias_Nm=0.2, quantization_Nm=0.01),
)


def _scenario(
    lean_rad: float, duration_s: float, sim: SimConfig | None = None
) -> Scenario[FixedPlan]:
    def plan(robot):
        posture = solve_standing_posture(robot)
        target = posture.joint_positions.copy()
        # Ankles pitched: the body leans forward past its toes and topples (0: it stands).
        for side in ("R", "L"):
            target[robot.joint_index(f"{side}_ANKLE_P")] -= lean_rad
        return FixedPlan(posture.q, PostureHoldController(target))

    return Scenario.assemble(RobotConfig(), sim or SimConfig(), 0.0, None, duration_s, plan)


def test_standing_is_no_fall_for_the_sensors_nor_the_truth():
    run = run_scenario(_scenario(0.0, 2.0), show_progress=False)
    assert not run.fall().fell and not run.truth_fall().fell


@pytest.mark.parametrize("lean_rad", [0.5, -0.5], ids=["forward", "backward"])
def test_a_topple_is_told_by_the_sensors_no_later_than_by_the_truth(lean_rad):
    run = run_scenario(_scenario(lean_rad, 4.0), show_progress=False)
    sensed, truth = run.fall(), run.truth_fall()
    assert truth.fell, "the scenario must topple"
    assert sensed.fell, sensed
    assert sensed.time_s is not None and truth.time_s is not None
    # The IMU's attitude estimate trails the base's true tilt by a few periods (the filter
    # leans on the accelerometer, which reads less than g while the robot falls).
    assert sensed.time_s <= truth.time_s + 0.1
    assert np.isfinite(sensed.time_s) and sensed.time_s > 0.1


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
    scenario = _scenario(lean_rad, 3.0, SENSING)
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
    assert by_table.verdict == by_reading.verdict == FallMonitor(robot).judge(table)
    fell = by_table.verdict
    assert fell.fell is (lean_rad > 0 or tamper is not None)
    if tamper is _saturated:
        assert "WAIST_P" in fell.reason
    if tamper is _unloaded:
        assert "soles carried" in fell.reason
