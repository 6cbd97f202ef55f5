"""The fall verdict of a run comes from the sensors; the simulator's truth cross-checks it."""

import numpy as np
import pytest

from exobench.control.posture_hold import PostureHoldController
from exobench.experiments.scenario import FixedPlan, Scenario, run_scenario
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig


def _scenario(lean_rad: float, duration_s: float) -> Scenario[FixedPlan]:
    def plan(robot):
        posture = solve_standing_posture(robot)
        target = posture.joint_positions.copy()
        # Ankles pitched: the body leans forward past its toes and topples (0: it stands).
        for side in ("R", "L"):
            target[robot.joint_index(f"{side}_ANKLE_P")] -= lean_rad
        return FixedPlan(posture.q, PostureHoldController(target))

    return Scenario.assemble(RobotConfig(), SimConfig(), 0.0, None, duration_s, plan)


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
