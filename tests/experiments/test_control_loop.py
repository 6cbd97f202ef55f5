"""The one control loop, on an analytic robot: read, step, command, record, in that order."""

import numpy as np
import pytest

from exobench.experiments.control_loop import run_control_loop
from exobench.experiments.recorder import Recorder
from exobench.experiments.sensor_recorder import SensorRecorder
from exobench.robot.interface import JointCommand, Sensors, Wrench

PERIOD = 0.01


class FirstOrderJoints:
    """Joints that close half the gap to their target each control period (known response)."""

    control_period_s = PERIOD

    def __init__(self, q0):
        self.q = np.asarray(q0, dtype=float)
        self.time_s = 0.0
        self.reads = 0

    def read(self):
        self.reads += 1
        zero = np.zeros(3)
        wrench = Wrench(zero, zero)
        return Sensors(
            self.time_s, self.q.copy(), np.zeros_like(self.q), -self.q, {"r": wrench}, zero, zero
        )

    def command(self, command):
        self.q = self.q + 0.5 * (command.positions_rad - self.q)
        self.time_s += PERIOD


class GoTo:
    """Commands a fixed target; remembers what reset saw."""

    def __init__(self, target):
        self.target = np.asarray(target, dtype=float)
        self.reset_reading = None
        self.steps = 0

    def reset(self, sensors):
        self.reset_reading = sensors

    def step(self, sensors):
        self.steps += 1
        return JointCommand(self.target)


class Journal(Recorder):
    def __init__(self):
        self.events = []

    def start(self, sensors, controller):
        self.events.append(("start", sensors.time_s))

    def after_step(self, k, sensors, controller):
        self.events.append(("step", k, sensors.time_s, controller.steps))

    def after_command(self, k, sensors, controller):
        self.events.append(("command", k, sensors.time_s))

    def finish(self, sensors, controller):
        self.events.append(("finish", sensors.time_s))


def test_loop_reads_once_per_period_and_records_in_order():
    robot = FirstOrderJoints([0.0, 1.0])
    controller = GoTo([1.0, 1.0])
    journal, sensors = Journal(), SensorRecorder()
    timing = run_control_loop(robot, controller, 4, (journal, sensors), show_progress=False)
    assert robot.reads == 5 and controller.steps == 4 and len(timing.step_us) == 4
    assert controller.reset_reading.time_s == 0.0
    t = [round(k * PERIOD, 9) for k in range(5)]
    expected = [("start", 0.0)]
    for k in range(4):
        expected += [("step", k, t[k], k + 1), ("command", k, t[k + 1])]
    expected.append(("finish", t[4]))
    rounded = [tuple(round(v, 9) if isinstance(v, float) else v for v in e) for e in journal.events]
    assert rounded == expected
    table = sensors.table()
    assert table.shape == (5, 1 + 3 * 2 + 6 + 6)
    # The first joint closes half its gap to 1 each period: 1 − 2⁻ᵏ.
    np.testing.assert_allclose(table[:, 1], [1 - 0.5**k for k in range(5)])
    np.testing.assert_allclose(table[:, 2], 1.0)
    assert timing.wall_s > 0


def test_a_failing_controller_stops_the_loop():
    class Broken(GoTo):
        def step(self, sensors):
            raise RuntimeError("broken")

    with pytest.raises(RuntimeError):
        run_control_loop(FirstOrderJoints([0.0]), Broken([0.0]), 3, show_progress=False)
