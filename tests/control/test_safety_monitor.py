"""The safety monitor holds the tracker where it is once a limit is passed, for good."""

import numpy as np

from exobench.control.safety_monitor import SafetyMonitor, SafetyMonitorConfig
from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_run import lift_scenario, simulate_lift
from exobench.experiments.sensor_table import sensor_columns


def _lift(safety, duration_s=6.0):
    scenario = lift_scenario(LiftRunConfig(duration_s=duration_s, safety=safety, render=False))
    return scenario, simulate_lift(scenario, show_progress=False)


def test_no_limit_passed_no_hold_and_the_tracker_runs_as_without_a_monitor():
    watched, recording = _lift(SafetyMonitorConfig())
    assert isinstance(watched.plan.controller, SafetyMonitor)
    assert watched.plan.safety is not None and watched.plan.safety.held_at_s is None
    bare, unwatched = _lift(SafetyMonitorConfig(enabled=False))
    assert bare.plan.safety is None
    np.testing.assert_array_equal(recording.run.series, unwatched.run.series)
    assert recording.controller_log[:, 1].max() > 0.05  # it lifted


def test_a_torque_past_the_limit_holds_the_path_where_it_was():
    # A limit the lift's waist torque passes (60 % of 100 N·m): held early in the lift.
    scenario, recording = _lift(SafetyMonitorConfig(torque_share_max=0.6, periods=4))
    monitor = scenario.plan.safety
    assert monitor is not None and monitor.held_at_s is not None
    assert "assisted joint torque" in monitor.reason and "past 60 N·m" in monitor.reason
    log = recording.controller_log
    after = log[:, 0] > monitor.held_at_s
    assert np.all(log[after, 1] == log[after, 1][0]) and np.all(log[after, 2] == 0.0)
    # The torque was past the limit for the periods asked, and the robot stood still after.
    columns = sensor_columns(scenario.robot)
    waist = recording.run.series[:, columns.index("jointTorques_WAIST_P_Nm")]
    times = recording.run.series[:, 0]
    at_trip = np.searchsorted(times, monitor.held_at_s)
    assert np.all(np.abs(waist[at_trip - 3 : at_trip + 1]) > 60.0)
    assert not recording.run.fall().fell


def test_the_path_speed_limit_holds_too():
    scenario, recording = _lift(SafetyMonitorConfig(path_speed_max_per_s=0.02, periods=2))
    monitor = scenario.plan.safety
    assert monitor is not None and monitor.held_at_s is not None
    assert "path speed" in monitor.reason and "past 0.02/s" in monitor.reason
    # Held as soon as the lift sped up: well short of the lift's end.
    assert recording.controller_log[-1, 1] < 0.5 * scenario.plan.lift_end_x
