import numpy as np
import pytest

from exobench.control.path_command import PathCommand
from exobench.control.torque_tracking import TorqueTrackingConfig, TorqueTrackingController
from exobench.motion.path import JointPath
from exobench.motion.path_table import PathTable
from exobench.motion.trajectory import JointTrajectory
from exobench.robot.interface import Sensors, Wrench

X = np.linspace(0.0, 1.0, 101)
# A lift: the waist straightens (0.9 → 0 rad) and the torque it needs rises from −90 to −10 N·m,
# flat at both ends like a motion that starts and stops at rest.
BLEND = 0.5 - 0.5 * np.cos(np.pi * X)
NEED = PathTable(("WAIST_P",), X, -90.0 + 80.0 * BLEND)


def _controller(config=None):
    trajectory = JointTrajectory(X * 4.0, ("WAIST_P",), (0.9 * (1 - BLEND))[:, None])
    command = PathCommand(JointPath(trajectory), ("WAIST_P", "OTHER"), np.array([0.0, 0.3]))
    controller = TorqueTrackingController(command, NEED, 0, 0.005, config)
    controller.reset(_sensors(0.0))
    return controller


def _sensors(torque):
    zero = np.zeros(3)
    wrench = Wrench(zero, zero)
    return Sensors(
        0.0,
        np.zeros(2),
        np.zeros(2),
        np.array([torque, 0.0]),
        {"right": wrench, "left": wrench},
        zero,
        zero,
    )


def test_without_a_device_the_robot_stays_at_the_start():
    controller = _controller()
    for _ in range(2000):
        command = controller.step(_sensors(NEED.scalar(controller.x)[0]))
    assert controller.x == 0.0
    np.testing.assert_allclose(command.positions_rad, [0.9, 0.3])


def test_the_robot_moves_the_way_the_device_pushes_and_reaches_the_end():
    controller = _controller()
    # Over-support: the device pushes the trunk up, the servo resists with a positive torque.
    xs = []
    for _ in range(4000):
        controller.step(_sensors(5.0))
        xs.append(controller.x)
    assert xs[10] > 0.0  # no stall at the flat start (slope floor)
    assert np.all(np.diff(xs) >= 0)
    assert controller.x == 1.0  # no stall at the flat end either
    # Under-support pushes it back down.
    for _ in range(4000):
        controller.step(_sensors(-5.0))
    assert controller.x == 0.0


def test_the_step_is_the_singularity_robust_torque_balance():
    config = TorqueTrackingConfig(slope_floor_Nm=1.0)
    controller = _controller(config)
    controller.x = 0.5
    slope = NEED.scalar(0.5)[1]
    expected = slope / (slope**2 + config.sr_damping_Nm2) * (7.0 - config.torque_ref_Nm)
    assert controller.path_step(7.0) == pytest.approx(expected)
    assert controller.path_step(0.0) == 0.0
