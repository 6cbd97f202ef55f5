"""The controller's model off the robot's inertial parameters by a seeded draw; the world exact."""

import numpy as np
import pytest

from exobench.control.posture_hold import PostureHoldController
from exobench.experiments.scenario import FixedPlan, Scenario
from exobench.robot.inertial_error import InertialErrorConfig, with_inertial_errors
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig


def _masses(robot):
    return np.array([robot.pinocchio.inertias[i].mass for i in range(1, robot.pinocchio.njoints)])


def _levers(robot):
    return np.array([robot.pinocchio.inertias[i].lever for i in range(1, robot.pinocchio.njoints)])


def test_no_error_is_the_robot_itself(jvrc):
    assert with_inertial_errors(jvrc, InertialErrorConfig()) is jvrc


def test_masses_and_centres_are_off_by_the_spread_and_the_seed(jvrc):
    config = InertialErrorConfig(mass_rel=0.1, com_m=0.01, seed=7)
    wrong = with_inertial_errors(jvrc, config)
    ratio = _masses(wrong) / _masses(jvrc)
    heavy = _masses(jvrc) > 0
    assert np.all(np.abs(ratio[heavy] - 1.0) <= 0.3 + 1e-12)  # clipped to ±3 σ
    assert np.std(ratio[heavy]) == pytest.approx(0.1, rel=0.4)
    shift = _levers(wrong) - _levers(jvrc)
    assert np.std(shift[heavy]) == pytest.approx(0.01, rel=0.4)
    # The rotational inertia scales with the mass (the body's shape unchanged).
    i = int(np.argmax(_masses(jvrc))) + 1
    np.testing.assert_allclose(
        wrong.pinocchio.inertias[i].inertia,
        jvrc.pinocchio.inertias[i].inertia * ratio[i - 1],
        rtol=1e-12,
    )
    again = with_inertial_errors(jvrc, config)
    np.testing.assert_array_equal(_masses(again), _masses(wrong))
    other = with_inertial_errors(jvrc, config.model_copy(update={"seed": 8}))
    assert not np.allclose(_masses(other), _masses(wrong))
    # The true model is untouched.
    assert jvrc.total_mass_kg == pytest.approx(RobotConfig().load(False, 0.0).total_mass_kg)


def test_the_loads_stay_exact_and_the_world_keeps_the_true_robot():
    robot = RobotConfig(model_error=InertialErrorConfig(mass_rel=0.1, seed=2))
    believed_bare = robot.load_believed(False, 0.0)
    believed = robot.load_believed(False, 2.5)
    assert believed.total_mass_kg - believed_bare.total_mass_kg == pytest.approx(5.0, abs=1e-9)
    true = robot.load(False, 2.5)
    assert abs(believed.total_mass_kg - true.total_mass_kg) > 0.05
    seen = {}

    def plan(model):
        seen["model"] = model
        return FixedPlan(
            model.configuration(np.zeros(model.n_joints)),
            PostureHoldController(np.zeros(model.n_joints)),
        )

    scenario = Scenario.assemble(robot, SimConfig(), 2.5, None, 1.0, plan)
    assert scenario.robot.total_mass_kg == pytest.approx(true.total_mass_kg)
    assert seen["model"].total_mass_kg == pytest.approx(believed.total_mass_kg)
