"""`VectorFieldTracker` on an analytic relaxed body: the Chapter 5 behaviours, fast.

The body is quasi-static: the assisted joint's torque sensor reads ``τ_j = f(x) − τ_dev`` (the
joint carries what the device does not), so the tracker sees the device only through ``τ_j``.
"""

import numpy as np
import pytest

from exobench.control.path_command import PathCommand
from exobench.control.vector_field import VectorFieldTracker
from exobench.errors import SimulationError
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.motion.path import JointPath
from exobench.motion.path_table import PathTable
from exobench.motion.trajectory import JointTrajectory
from exobench.motion.vector_field import VectorField
from exobench.robot.interface import Sensors, Wrench

PERIOD = 0.005
X = np.linspace(0.0, 1.0, 301)
THIRD = 1.0 / 3.0
_UP = 0.5 - 0.5 * np.cos(np.pi * np.clip(X / THIRD, 0, 1))
_DOWN = 0.5 - 0.5 * np.cos(np.pi * np.clip((X - 2 * THIRD) / THIRD, 0, 1))
# Lift (−90 → −10 N·m) as the waist straightens from 0.9 rad, hold, lower back.
NEED = PathTable(("WAIST_P",), X, -90.0 + 80.0 * _UP - 80.0 * _DOWN)
ANGLE = 0.9 * (1.0 - _UP) + 0.9 * _DOWN


def _sensors(t, torque):
    zero = np.zeros(3)
    wrench = Wrench(zero, zero)
    return Sensors(t, np.zeros(2), np.zeros(2), np.array([torque, 0.0]), {"r": wrench}, zero, zero)


def _tracker():
    trajectory = JointTrajectory(X * 12.0, ("WAIST_P",), ANGLE[:, None])
    command = PathCommand(JointPath(trajectory), ("WAIST_P", "OTHER"), np.array([0.9, 0.3]))
    observer = AssistTorqueObserver(NEED, None, 20.0, PERIOD)
    tracker = VectorFieldTracker(command, VectorField(X, NEED.values[:, 0]), observer, 0, PERIOD)
    tracker.reset(_sensors(0.0, -90.0))
    return tracker


def _run(tracker, device_Nm, steps, start_s=0.0):
    xs, command = [], None
    for k in range(steps):
        torque = NEED.scalar(tracker.x)[0] - device_Nm
        command = tracker.step(_sensors(start_s + k * PERIOD, torque))
        xs.append(tracker.x)
    return np.array(xs), command


def test_step_before_reset_is_refused():
    trajectory = JointTrajectory(X, ("WAIST_P",), ANGLE[:, None])
    command = PathCommand(JointPath(trajectory), ("WAIST_P",), np.array([0.9]))
    observer = AssistTorqueObserver(NEED, None, 20.0, PERIOD)
    tracker = VectorFieldTracker(command, VectorField(X, NEED.values[:, 0]), observer, 0, PERIOD)
    with pytest.raises(SimulationError):
        tracker.step(_sensors(0.0, -90.0))


def test_without_a_device_the_robot_stays_bent():
    tracker = _tracker()
    xs, command = _run(tracker, 0.0, 2000)
    assert xs.max() == 0.0
    np.testing.assert_allclose(command.positions_rad, [0.9, 0.3])
    assert tracker.assist_estimate_Nm == pytest.approx(0.0, abs=1e-9)


def test_too_little_assist_keeps_the_start_posture_and_is_observed():
    tracker = _tracker()
    xs, _ = _run(tracker, -50.0, 2000)
    assert xs.max() == 0.0
    # The observer's estimate converges to the device's torque (f(x) − τ_j).
    assert tracker.assist_estimate_Nm == pytest.approx(-50.0, abs=1e-6)


def test_enough_assist_lifts_holds_and_switch_off_lowers():
    tracker = _tracker()
    on, _ = _run(tracker, -95.0, 4000)
    # It lifts without going back, crosses the hold on the flow, and waits at the start of the
    # lowering while the device still supports more than the lowering needs.
    assert on[-1] > 2 * THIRD - 0.05 and on.max() < 2 * THIRD + 0.02
    assert (np.maximum.accumulate(on) - on).max() < 0.005
    assert np.abs(np.diff(on)).max() <= 0.1 * PERIOD + 1e-12  # the rate bound
    off, command = _run(tracker, 0.0, 4000, start_s=20.0)
    assert off[-1] == 1.0  # switched off: it puts the load down to the end of the sequence
    np.testing.assert_allclose(command.positions_rad, [0.9, 0.3], atol=1e-6)
