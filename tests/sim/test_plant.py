import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import SimulationError
from exobench.robot.interface import JointCommand
from exobench.robot.model import load_robot_model
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import NoiseConfig, SimConfig
from exobench.sim.ground_truth import sole_contact_forces
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene
from tests.sim.helpers import hold, standing_plant

G = 9.81


@pytest.mark.parametrize("loaded", [False, True], ids=["bare", "loaded"])
def test_ankle_ft_sensors_carry_the_weight_in_quiet_standing(jvrc, jvrc_loaded, loaded):
    robot = jvrc_loaded if loaded else jvrc
    plant, command = standing_plant(robot)
    hold(plant, command, 1.5)
    sensors = plant.read()
    total = sum(w.force_N[2] for w in sensors.foot_wrenches.values())
    assert total == pytest.approx(robot.total_mass_kg * G, rel=0.01)
    # Each sensor agrees with the solver's contact force on its sole (feet flat: same axes).
    truth = sole_contact_forces(plant.model, plant.data, plant.scene.sole_geoms)
    for side, wrench in sensors.foot_wrenches.items():
        np.testing.assert_allclose(wrench.force_N, truth[side], atol=0.5)
    # The logged ground truth carries the same weight.
    logged = plant.truth.as_array()[-200:]
    assert logged[:, [13, 16]].sum(axis=1).mean() == pytest.approx(
        robot.total_mass_kg * G, rel=1e-3
    )


def test_joint_torque_sensor_is_the_saturated_pd_servo_torque(jvrc):
    # One physics step per control period, so that the state the servo acted on is the previous
    # reading: τ = clip(kp (q_cmd − q) + kd ((q_cmd − q_cmd_prev) / T − q̇), ±100).
    period = 0.002
    plant, command = standing_plant(jvrc, SimConfig(physics_dt_s=period, control_period_s=period))
    scene = plant.scene
    hold(plant, command, 0.3)
    before = plant.read()
    previous = command.positions_rad.copy()
    targets = previous.copy()
    shoulder = jvrc.joint_index("R_SHOULDER_P")
    elbow = jvrc.joint_index("L_ELBOW_P")
    targets[elbow] -= 0.05  # a step the arm must follow
    saturated = False
    for k in range(60):
        targets = targets.copy()
        targets[shoulder] = command.positions_rad[shoulder] - 0.5 * np.sin(0.05 * k)
        if k == 30:
            targets[jvrc.joint_index("L_ELBOW_Y")] += 1.5  # far: saturates
        plant.command(JointCommand(targets))
        after = plant.read()
        error = targets - before.joint_positions_rad
        rate_error = (targets - previous) / period - before.joint_velocities_rad_s
        expected = np.clip(scene.kp * error + scene.kd * rate_error, -100.0, 100.0)
        np.testing.assert_allclose(after.joint_torques_Nm, expected, atol=1e-8)
        saturated |= bool(np.any(np.abs(after.joint_torques_Nm) == 100.0))
        previous, before = targets, after
    assert saturated
    np.testing.assert_allclose(
        before.joint_positions_rad, plant.data.qpos[scene.qpos_index], atol=1e-12
    )


def test_imu_reads_gravity_and_no_rotation_at_rest(jvrc):
    plant, command = standing_plant(jvrc)
    hold(plant, command, 1.0)
    gyro, accel = [], []
    for _ in range(200):
        plant.command(command)
        sensors = plant.read()
        gyro.append(sensors.gyro_rad_s)
        accel.append(sensors.accelerometer_m_s2)
    # At rest the accelerometer reads gravity in the IMU frame (JVRC-1's is the pelvis frame),
    # whose slight tilt under the servos' compliance comes from the ground-truth base pose.
    # Averaged over 1 s the small servo sway (~0.3 mrad at 1.5 Hz) cancels out.
    qw, qx, qy, qz = plant.truth.as_array()[-200:, 4:8].mean(axis=0)
    rotation = pin.Quaternion(qw, qx, qy, qz).normalized().toRotationMatrix()
    np.testing.assert_allclose(np.mean(accel, axis=0), rotation.T @ [0, 0, G], atol=2e-3)
    np.testing.assert_allclose(np.mean(gyro, axis=0), 0.0, atol=1e-3)
    assert np.abs(gyro).max() < 0.02


def _readings(seed: int, steps: int = 60) -> np.ndarray:
    robot = load_robot_model()
    noise = NoiseConfig(seed=seed, encoder_rad=1e-4, joint_torque_Nm=0.1, force_N=1.0)
    plant, command = standing_plant(robot, SimConfig(noise=noise))
    rows = []
    for _ in range(steps):
        plant.command(command)
        s = plant.read()
        rows.append(
            np.concatenate(
                [s.joint_positions_rad, s.joint_torques_Nm, s.foot_wrenches["right"].force_N]
            )
        )
    return np.array(rows)


def test_same_seed_same_readings_and_another_seed_other_noise():
    first, again, other = _readings(1), _readings(1), _readings(2)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)


def test_noise_has_the_configured_spread(jvrc):
    noise = NoiseConfig(seed=0, force_N=2.0)
    plant, command = standing_plant(jvrc, SimConfig(noise=noise))
    hold(plant, command, 1.0)
    samples = np.array([plant.read().foot_wrenches["left"].force_N[0] for _ in range(4000)])
    # The state does not move between reads, so the spread is the noise's alone.
    assert samples.std() == pytest.approx(2.0, rel=0.05)


def test_non_finite_command_is_refused(jvrc):
    plant, command = standing_plant(jvrc)
    bad = command.positions_rad.copy()
    bad[0] = np.nan
    with pytest.raises(SimulationError, match="finite"):
        plant.command(JointCommand(bad))


def test_robot_on_a_stand_hangs_still_with_unloaded_feet():
    robot = load_robot_model(fixed_base=True)
    config = SimConfig(fixed_base=True, base_height_m=1.2)
    posture = solve_standing_posture(robot)
    plant = MujocoPlant(build_scene(robot, config), posture.q)
    hold(plant, JointCommand(posture.joint_positions), 0.5)
    sensors = plant.read()
    for wrench in sensors.foot_wrenches.values():
        np.testing.assert_allclose(wrench.force_N, 0.0, atol=1e-6)
    np.testing.assert_allclose(plant.truth.as_array()[-1, 1:4], [0, 0, 1.2], atol=1e-12)


@pytest.mark.parametrize("settle_s", [0.0, 1.0], ids=["from-rest", "pre-settled"])
def test_a_pre_settled_start_has_no_transient(jvrc_loaded, settle_s):
    from exobench.robot.floating_base import configuration_with_foot_fixed

    robot = jvrc_loaded
    joints = solve_standing_posture(robot).joint_positions.copy()
    joints[robot.joint_index("WAIST_P")] = 0.7  # bent: the waist holds about 60 N·m
    q = configuration_with_foot_fixed(robot, joints, "right_sole", pin.SE3.Identity())
    plant = MujocoPlant(build_scene(robot, SimConfig(settle_s=settle_s)), q)
    waist = robot.joint_index("WAIST_P")
    torques, speeds = [], []
    for _ in range(100):  # 0.5 s
        sensors = plant.read()
        torques.append(sensors.joint_torques_Nm[waist])
        speeds.append(np.abs(sensors.joint_velocities_rad_s).max())
        plant.command(JointCommand(positions_rad=joints))
    swing = max(torques) - min(torques)
    assert plant.truth.as_array()[0, 0] == pytest.approx(0.0, abs=1e-9)
    if settle_s > 0:
        # Settled before t = 0: the holding torque is there from the first reading, and stays.
        assert swing < 2.0 and max(speeds) < 0.02
    else:
        # From rest the servo must first sag into the load: a transient of tens of N·m.
        assert swing > 20.0
