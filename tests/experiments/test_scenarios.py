"""Every scenario the commands build compiles, steps, stays finite and is deterministic."""

import numpy as np
import pytest

from exobench.control.controller import Controller, PathFollower
from exobench.control.servo import TrajectoryPlaybackController
from exobench.devices.config import IdealTorqueConfig, PassiveElasticConfig, TorquePoint
from exobench.experiments.hold import hold_scenario
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.lift_config import LiftRunConfig, TorqueTrackingControllerConfig
from exobench.experiments.lift_run import lift_scenario
from exobench.experiments.path_run import run_path_scenario
from exobench.experiments.scenario import run_scenario
from exobench.experiments.stand import StandConfig, stand_scenario
from exobench.motion.trajectory import JointTrajectory

DURATION_S = 0.15
IDEAL = IdealTorqueConfig(
    profile=(TorquePoint(time_s=0.0, torque_Nm=0.0), TorquePoint(time_s=0.1, torque_Nm=20.0)),
)
SCENARIOS = {
    "stand": lambda: stand_scenario(StandConfig(duration_s=DURATION_S, snapshot=False)),
    "stand-loaded": lambda: stand_scenario(
        StandConfig(duration_s=DURATION_S, load_kg_per_wrist=3.0, snapshot=False)
    ),
    "hold-pneumatic": lambda: hold_scenario(HoldConfig(duration_s=DURATION_S, snapshot=False)),
    "hold-passive": lambda: hold_scenario(
        HoldConfig(duration_s=DURATION_S, device=PassiveElasticConfig(), snapshot=False)
    ),
    "hold-ideal": lambda: hold_scenario(
        HoldConfig(duration_s=DURATION_S, device=IDEAL, snapshot=False)
    ),
    "hold-none": lambda: hold_scenario(
        HoldConfig(duration_s=DURATION_S, device=None, snapshot=False)
    ),
    "lift-vector-field": lambda: lift_scenario(LiftRunConfig(duration_s=DURATION_S, render=False)),
    "lift-torque-tracking": lambda: lift_scenario(
        LiftRunConfig(
            duration_s=DURATION_S, controller=TorqueTrackingControllerConfig(), render=False
        )
    ),
}


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_scenario_compiles_steps_stays_finite_and_is_deterministic(name):
    runs = []
    for _ in range(2):
        scenario = SCENARIOS[name]()
        assert isinstance(scenario.controller, Controller)
        run = run_scenario(scenario, show_progress=False)
        assert run.series.shape[0] == scenario.steps + 1
        assert np.all(np.isfinite(run.series)) and np.all(np.isfinite(run.truth))
        assert run.plant.warning_count() == 0 and not run.fall().fell
        # The sensors' clock advances one control period per row.
        np.testing.assert_allclose(np.diff(run.series[:, 0]), scenario.sim.control_period_s)
        runs.append(run)
    np.testing.assert_array_equal(runs[0].series, runs[1].series)
    np.testing.assert_array_equal(runs[0].truth, runs[1].truth)
    assert len(runs[0].plant.scene.devices) == len(SCENARIOS[name]().devices)


def test_path_run_records_the_tracker_state_and_postures():
    scenario = lift_scenario(LiftRunConfig(duration_s=0.2, render=False))
    assert isinstance(scenario.controller, PathFollower)
    record = run_path_scenario(scenario, scenario.plan.reference, show_progress=False)
    assert record.controller_log.shape == (scenario.steps, 5)
    np.testing.assert_array_equal(record.controller_log[:, 0], record.run.series[:-1, 0])
    assert [round(p.time_s, 6) for p in record.postures] == [0.005, 0.105]
    assert np.all(np.isfinite(record.controller_log))


def test_replay_without_devices_keeps_robot_world_and_start():
    scenario = hold_scenario(HoldConfig(duration_s=DURATION_S, snapshot=False))
    robot = scenario.robot
    held = scenario.plan.initial_q[robot.nq - robot.n_joints :]
    trajectory = JointTrajectory(np.array([0.0, 1.0]), robot.joint_names, np.vstack([held, held]))
    replay = scenario.without_devices(
        TrajectoryPlaybackController(trajectory, robot.joint_names, held)
    )
    assert replay.devices == () and replay.robot is robot and replay.sim is scenario.sim
    np.testing.assert_array_equal(replay.plan.initial_q, scenario.plan.initial_q)
    run = run_scenario(replay, show_progress=False)
    assert np.all(np.isfinite(run.series)) and run.device_truth.size == 0
