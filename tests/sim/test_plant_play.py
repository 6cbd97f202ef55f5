"""`MujocoPlant.play` is ``command`` then ``read`` per period, bit for bit, in one compiled call.

Same readings (noise and torque sensing included), same truth rows, same final state, and the
plant carries on from there as if it had been stepped period by period.
"""

from __future__ import annotations

import numpy as np
import pytest

from exobench.devices import build_device
from exobench.devices.config import PassiveElasticConfig
from exobench.errors import SimulationError
from exobench.experiments.sensor_table import sensor_row
from exobench.robot.bundled_robots import robot_description
from exobench.robot.interface import JointCommand
from exobench.robot.model import load_robot_model
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import NoiseConfig, SimConfig, TorqueSensingConfig
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene
from tests.robot.test_bundled_robots import _needs_provider

NOISY = SimConfig(
    noise=NoiseConfig(
        encoder_rad=1e-4,
        joint_velocity_rad_s=1e-3,
        joint_torque_Nm=1.0,
        force_N=2.0,
        gyro_rad_s=0.01,
        seed=11,
    ),
    torque_sensing=TorqueSensingConfig(bias_Nm=0.3, quantization_Nm=0.01),
)


def _sway(start: np.ndarray, periods: int, seed: int = 3) -> np.ndarray:
    """A sway of every joint around ``start``, one target row per period [rad]."""
    rng = np.random.default_rng(seed)
    amplitude = rng.uniform(-0.05, 0.05, start.size)
    t = np.arange(periods) * 0.005
    return start + amplitude * np.sin(2.0 * np.pi * 0.8 * t)[:, None]


def _stepped(plant: MujocoPlant, targets: np.ndarray) -> np.ndarray:
    rows = []
    for target in targets:
        plant.command(JointCommand(target))
        rows.append(sensor_row(plant.read()))
    return np.array(rows)


def _state(plant: MujocoPlant) -> tuple[np.ndarray, ...]:
    d = plant.data
    return (np.array(d.qpos), np.array(d.qvel), np.array(d.sensordata), np.array([d.time]))


@pytest.mark.parametrize("config", [SimConfig(), NOISY], ids=["clean", "noisy"])
def test_play_is_command_then_read_bit_for_bit(jvrc_loaded, config):
    posture = solve_standing_posture(jvrc_loaded)
    targets = _sway(posture.joint_positions, 450)  # more than one batch of periods
    stepped = MujocoPlant(build_scene(jvrc_loaded, config), posture.q, noise_stream=(4,))
    played = MujocoPlant(build_scene(jvrc_loaded, config), posture.q, noise_stream=(4,))
    assert played.plays_compiled
    first = sensor_row(stepped.read())
    np.testing.assert_array_equal(sensor_row(played.read()), first)
    batches: list[int] = []
    clock = played.period_times(451)
    readings = played.play(targets, batches.append)
    assert sum(batches) == 450 and len(batches) == 3
    np.testing.assert_array_equal(readings, _stepped(stepped, targets))
    np.testing.assert_array_equal(played.truth.as_array(), stepped.truth.as_array())
    for a, b in zip(_state(played), _state(stepped), strict=True):
        np.testing.assert_array_equal(a, b)
    # A reading after period k carries the time period k + 1 starts at.
    np.testing.assert_array_equal(readings[:, 0], clock[1:])
    if config is NOISY:
        # The noise is on: two readings of a still sensor differ.
        assert np.std(np.diff(readings[:, 1])) > 0


def test_a_played_plant_carries_on_as_a_stepped_one(jvrc):
    posture = solve_standing_posture(jvrc)
    targets = _sway(posture.joint_positions, 120)
    stepped = MujocoPlant(build_scene(jvrc, NOISY), posture.q)
    played = MujocoPlant(build_scene(jvrc, NOISY), posture.q)
    _stepped(stepped, targets)
    played.play(targets[:60])
    _stepped(played, targets[60:90])
    played.play(targets[90:])
    for a, b in zip(_state(played), _state(stepped), strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(played.truth.as_array(), stepped.truth.as_array())


def test_period_times_are_the_readings_clock(jvrc):
    posture = solve_standing_posture(jvrc)
    plant = MujocoPlant(build_scene(jvrc), posture.q)
    times = plant.period_times(40)
    seen = []
    for _ in range(40):
        seen.append(plant.read().time_s)
        plant.command(JointCommand(posture.joint_positions))
    np.testing.assert_array_equal(times, seen)


def test_bad_plans_are_refused(jvrc):
    posture = solve_standing_posture(jvrc)
    plant = MujocoPlant(build_scene(jvrc), posture.q)
    start = posture.joint_positions
    with pytest.raises(SimulationError, match="finite angles"):
        plant.play(np.tile(start, (3, 1))[:, :-1])
    bad = np.tile(start, (3, 1))
    bad[1, 0] = np.nan
    with pytest.raises(SimulationError, match="finite angles"):
        plant.play(bad)
    assert plant.time_s == 0.0


def test_a_plant_whose_device_acts_in_the_step_does_not_play(jvrc):
    posture = solve_standing_posture(jvrc)
    device = build_device(jvrc, PassiveElasticConfig())
    plant = MujocoPlant(build_scene(jvrc, None, (device,)), posture.q)
    assert not plant.plays_compiled
    with pytest.raises(SimulationError, match="cannot play"):
        plant.play(np.tile(posture.joint_positions, (2, 1)))
    python = MujocoPlant(build_scene(jvrc), posture.q, compiled=False)
    assert not python.plays_compiled


@pytest.mark.parametrize("played", [True, False], ids=["play", "command"])
def test_a_state_mujoco_finds_unstable_ends_the_run_as_a_divergence(jvrc, played):
    # MuJoCo resets a state it finds unstable (its clock too) and only warns: the plant must
    # tell a divergence, not carry on from the reset nor blame its own clock.
    posture = solve_standing_posture(jvrc)
    plant = MujocoPlant(build_scene(jvrc), posture.q)
    plant.data.qvel[10] = 1e12
    with pytest.raises(SimulationError, match=r"diverged at t = 0\.000 s \(MuJoCo: .*QVEL"):
        if played:
            plant.play(np.tile(posture.joint_positions, (5, 1)))
        else:
            for _ in range(5):
                plant.command(JointCommand(posture.joint_positions))


def test_a_plant_that_logs_no_truth_plays_the_same_and_logs_none(jvrc):
    posture = solve_standing_posture(jvrc)
    targets = _sway(posture.joint_positions, 80)
    stepped = MujocoPlant(build_scene(jvrc), posture.q, record_truth=False)
    played = MujocoPlant(build_scene(jvrc), posture.q, record_truth=False)
    np.testing.assert_array_equal(played.play(targets), _stepped(stepped, targets))
    assert len(played.truth) == 0 and len(stepped.truth) == 0
    for a, b in zip(_state(played), _state(stepped), strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_other_robots_play_as_they_step(name):
    # Their sensor blocks lie otherwise (other joints, other soles' addresses).
    _needs_provider(name)
    robot = load_robot_model(robot_description(name))
    posture = solve_standing_posture(robot)
    targets = _sway(posture.joint_positions, 60)
    stepped = MujocoPlant(build_scene(robot, NOISY), posture.q)
    played = MujocoPlant(build_scene(robot, NOISY), posture.q)
    np.testing.assert_array_equal(sensor_row(played.read()), sensor_row(stepped.read()))
    np.testing.assert_array_equal(played.play(targets), _stepped(stepped, targets))
    np.testing.assert_array_equal(played.truth.as_array(), stepped.truth.as_array())
