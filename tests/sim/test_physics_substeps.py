"""The compiled control period (`servo_substeps`, `pneumatic_substeps`) is the Python loop.

Each physics step of the Python loop and of the compiled one must produce the same doubles: the
state, every ground-truth row and every device-truth row, bit for bit, on moving commands,
valve switches inside a control period, and faults that start between two physics steps.
"""

from __future__ import annotations

import numpy as np
import pytest

from exobench.devices import build_device
from exobench.devices.config import PassiveElasticConfig, PneumaticLumbarConfig
from exobench.devices.faults import LeakFault, MuscleFailedFault, StrapSlipFault
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.robot.interface import JointCommand
from exobench.robot.model import load_robot_model
from exobench.robot.posture import PostureConfig
from exobench.robot.robot_config import wrist_loads
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene


def _drive(plant: MujocoPlant, start: np.ndarray, periods: int) -> None:
    """Command a slow sway of every joint around ``start`` (the servos' ramps all move)."""
    rng = np.random.default_rng(7)
    amplitude = rng.uniform(-0.05, 0.05, start.size)
    for k in range(periods):
        t = k * plant.control_period_s
        plant.command(JointCommand(start + amplitude * np.sin(2.0 * np.pi * 0.8 * t)))


def _arrays(plant: MujocoPlant) -> tuple[np.ndarray, ...]:
    data = plant.data
    return (
        plant.truth.as_array(),
        plant.device_truth.as_array(),
        np.array(data.qpos),
        np.array(data.qvel),
        np.array(data.sensordata),
        np.array([data.time]),
    )


def _assert_same(compiled: tuple[np.ndarray, ...], python: tuple[np.ndarray, ...]) -> None:
    for a, b in zip(compiled, python, strict=True):
        assert a.shape == b.shape
        np.testing.assert_array_equal(a, b)


def test_standing_robot_compiled_period_is_the_python_loop_bit_for_bit():
    robot = load_robot_model(point_masses=wrist_loads(2.0))
    posture = solve_standing_posture(robot)
    runs = {}
    for compiled in (True, False):
        plant = MujocoPlant(build_scene(robot), posture.q, compiled=compiled)
        assert plant._compiled is compiled
        _drive(plant, posture.joint_positions, 300)
        runs[compiled] = _arrays(plant)
    assert runs[True][0].shape == (300 * plant._substeps, 17)
    assert np.all(np.isfinite(runs[True][0]))
    _assert_same(runs[True], runs[False])


def test_compiled_period_without_truth_logs_nothing_and_moves_the_same():
    robot = load_robot_model()
    posture = solve_standing_posture(robot)
    states = []
    for compiled in (True, False):
        plant = MujocoPlant(build_scene(robot), posture.q, record_truth=False, compiled=compiled)
        _drive(plant, posture.joint_positions, 100)
        assert len(plant.truth) == 0
        states.append(_arrays(plant)[2:])
    _assert_same(states[0], states[1])


@pytest.mark.parametrize("with_faults", [False, True])
def test_pneumatic_device_compiled_period_is_the_python_loop_bit_for_bit(with_faults):
    robot = load_robot_model(point_masses=wrist_loads(2.0))
    # The valve opens and closes inside control periods (at 0.2012 s and 0.9013 s), a strap
    # slips and a muscle fails between two physics steps of a period.
    schedule = SwitchSchedule(
        events=(SwitchEvent(time_s=0.2012, active=True), SwitchEvent(time_s=0.9013, active=False))
    )
    faults = (
        (
            LeakFault(start_s=0.35, time_constant_s=1.5),
            StrapSlipFault(start_s=0.4023, strap="cuff_left", remaining_share=0.3),
            MuscleFailedFault(start_s=0.6031, side="right"),
        )
        if with_faults
        else ()
    )
    config = PneumaticLumbarConfig(schedule=schedule, faults=faults)
    posture = PostureConfig(name="bent").solve(robot)
    runs = {}
    for compiled in (True, False):
        device = build_device(robot, config)
        plant = MujocoPlant(build_scene(robot, devices=[device]), posture.q, compiled=compiled)
        assert plant._compiled is compiled
        _drive(plant, posture.joint_positions, 240)
        runs[compiled] = _arrays(plant)
        columns = list(plant.device_truth.columns)
    truth = runs[True][1]
    pressure = truth[:, columns.index("pressure_MPa")]
    assert pressure.max() > 0.1
    assert np.any(truth[:, columns.index("valve_open")] == 0.0)
    if with_faults:
        t = truth[:, 0]
        assert np.all(truth[t >= 0.6031, columns.index("muscle_right_force_N")] == 0.0)
    _assert_same(runs[True], runs[False])


def test_devices_without_a_compiled_period_run_in_python():
    robot = load_robot_model()
    device = build_device(robot, PassiveElasticConfig())
    posture = PostureConfig(name="bent").solve(robot)
    plant = MujocoPlant(build_scene(robot, devices=[device]), posture.q)
    assert not plant._compiled
    plant.command(JointCommand(posture.joint_positions))
    assert len(plant.device_truth) == plant._substeps
