"""Joint torques read as a motor-current estimate: constant offsets per joint and quantization."""

import numpy as np
import pytest

from exobench.robot.interface import Sensors, Wrench
from exobench.sim.config import JointDynamics, JointDynamicsConfig, SimConfig, TorqueSensingConfig
from exobench.sim.torque_sensing import MotorCurrentTorqueSensing
from tests.sim.helpers import hold, standing_plant


def _sensors(tau):
    zero = np.zeros(3)
    return Sensors(
        time_s=0.0,
        joint_positions_rad=np.zeros(tau.size),
        joint_velocities_rad_s=np.zeros(tau.size),
        joint_torques_Nm=np.asarray(tau, float),
        foot_wrenches={"right": Wrench(zero, zero)},
        gyro_rad_s=zero,
        accelerometer_m_s2=zero,
    )


def test_off_leaves_the_readings_alone():
    sensing = MotorCurrentTorqueSensing(TorqueSensingConfig(), 5, seed=3)
    tau = np.array([1.234567, -2.0, 0.0, 3.3, -0.01])
    assert not sensing.enabled
    np.testing.assert_array_equal(sensing.apply(_sensors(tau)).joint_torques_Nm, tau)


def test_offsets_belong_to_the_robot_and_the_seed():
    config = TorqueSensingConfig(bias_Nm=0.5)
    a = MotorCurrentTorqueSensing(config, 200, seed=3)
    again = MotorCurrentTorqueSensing(config, 200, seed=3)
    other = MotorCurrentTorqueSensing(config, 200, seed=4)
    np.testing.assert_array_equal(a.bias_Nm, again.bias_Nm)
    assert not np.allclose(a.bias_Nm, other.bias_Nm)
    assert np.std(a.bias_Nm) == pytest.approx(0.5, rel=0.15)
    tau = np.linspace(-10, 10, 200)
    # Constant: every reading of a run (and of every run on that robot) is off by the same.
    for _ in range(3):
        np.testing.assert_allclose(a.apply(_sensors(tau)).joint_torques_Nm - tau, a.bias_Nm)


def test_quantization_rounds_to_the_resolution():
    sensing = MotorCurrentTorqueSensing(TorqueSensingConfig(quantization_Nm=0.1), 4, seed=0)
    got = sensing.apply(_sensors(np.array([0.04, 0.06, -0.149, 12.3456]))).joint_torques_Nm
    np.testing.assert_allclose(got, [0.0, 0.1, -0.1, 12.3], atol=1e-12)


def test_the_plant_reads_the_motor_torque_offset_and_the_friction_is_not_in_it(jvrc):
    # Two identical worlds, one read through the offsets: the difference is the offsets exactly.
    sensing = TorqueSensingConfig(bias_Nm=0.3)
    plain, command = standing_plant(jvrc)
    offset, _ = standing_plant(jvrc, SimConfig(torque_sensing=sensing))
    hold(plain, command, 0.2)
    hold(offset, command, 0.2)
    difference = offset.read().joint_torques_Nm - plain.read().joint_torques_Nm
    np.testing.assert_allclose(difference, offset.torque_sensing.bias_Nm, atol=1e-9)
    # Joint friction in the plant: the motor's torque (the reading) is the servo's, whatever
    # part of it the friction takes before the link.
    rubbing = SimConfig(joints=JointDynamicsConfig(default=JointDynamics(frictionloss_Nm=1.0)))
    plant, command = standing_plant(jvrc, rubbing)
    hold(plant, command, 0.2)
    data = plant.data
    motor = data.actuator_force[plant.scene.actuator_index]
    np.testing.assert_allclose(plant.read().joint_torques_Nm, motor, atol=1e-9)
