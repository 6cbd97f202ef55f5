"""A playback runs through `run_open_loop`: the control loop's run, bit for bit, played at once."""

from __future__ import annotations

import numpy as np

from exobench.control.servo import TrajectoryPlaybackController
from exobench.experiments.hold import hold_scenario
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.recorder import Recorder
from exobench.experiments.scenario import FixedPlan, Scenario, run_scenario
from exobench.motion.trajectory import JointTrajectory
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
