"""The fall detector sees only sensors: IMU attitude, foot loads, torque limits."""

import numpy as np
import pytest

from exobench.estimation.fall_detector import G, SensorFallDetector
from exobench.robot.interface import Sensors, Wrench

WEIGHT_N = 500.0
LIMITS = np.array([100.0, 50.0])
DT = 0.005


def _reading(t, up=(0.0, 0.0, 1.0), gyro=(0.0, 0.0, 0.0), load=WEIGHT_N, tau=(0.0, 0.0)):
    half = np.array([0.0, 0.0, load / 2.0])
    return Sensors(
        time_s=t,
        joint_positions_rad=np.zeros(2),
        joint_velocities_rad_s=np.zeros(2),
        joint_torques_Nm=np.asarray(tau, float),
        foot_wrenches={"right": Wrench(half, np.zeros(3)), "left": Wrench(half, np.zeros(3))},
        gyro_rad_s=np.asarray(gyro, float),
        accelerometer_m_s2=G * np.asarray(up, float),
    )


def _detector():
    return SensorFallDetector(WEIGHT_N, LIMITS, ("A", "B"))


def test_quiet_standing_on_a_pitched_base_is_no_fall():
    # The base starts pitched by half a radian (a lift starts bent): that is its start attitude.
    pitched = (np.sin(0.5), 0.0, np.cos(0.5))
    detector = _detector()
    detector.reset(_reading(0.0, up=pitched))
    for k in range(1, 400):
        assert not detector.step(_reading(k * DT, up=pitched)).fell
    assert detector.tilt_rad == pytest.approx(0.5, abs=1e-9)
    assert detector.tilt_beyond_start_rad == pytest.approx(0.0, abs=1e-9)


def test_rising_from_a_stoop_is_no_fall_but_tipping_further_is():
    detector = _detector()
    start = 0.8
    detector.reset(_reading(0.0, up=(np.sin(start), 0.0, np.cos(start))))
    # Gravity seen from a base pitched by `angle`, and the gyro that turns it so.
    path = np.concatenate([np.linspace(start, 0.0, 200), np.linspace(0.0, 1.6, 400)[1:]])
    rates = -np.gradient(path, DT)
    upright = False
    for k, (angle, rate) in enumerate(zip(path, rates, strict=True), start=1):
        up = (np.sin(angle), 0.0, np.cos(angle))
        if detector.step(_reading(k * DT, up=up, gyro=(0.0, rate, 0.0))).fell:
            break
        upright = upright or angle == 0.0
    assert upright  # upright again, 0.8 rad from the start: no fall
    assert detector.verdict.fell and "from the vertical" in detector.verdict.reason
    assert detector.tilt_rad == pytest.approx(start + 0.6, abs=0.01)


def test_a_tilt_read_by_the_gyro_is_a_fall_at_the_limit():
    rate = 1.0  # [rad/s] about the IMU's y axis
    detector = _detector()
    detector.reset(_reading(0.0))
    for k in range(1, 400):
        t = k * DT
        angle = rate * t
        # The accelerometer turns with the base: gravity seen from a frame pitched by `angle`.
        up = (-np.sin(angle), 0.0, np.cos(angle))
        verdict = detector.step(_reading(t, up=up, gyro=(0.0, rate, 0.0)))
        if verdict.fell:
            break
    assert verdict.fell and "tilted" in verdict.reason
    assert verdict.time_s == pytest.approx(0.6 / rate, abs=2 * DT)


def test_the_gyro_alone_carries_the_attitude_through_a_free_fall():
    # In free fall the accelerometer reads nothing: the gyro keeps the estimate going.
    detector = _detector()
    detector.reset(_reading(0.0))
    for k in range(1, 200):
        detector.step(_reading(k * DT, up=(0.0, 0.0, 0.0), gyro=(1.0, 0.0, 0.0)))
    assert detector.verdict.fell and detector.verdict.time_s == pytest.approx(0.6, abs=2 * DT)


def test_soles_that_stop_carrying_the_weight_are_a_fall_after_the_window():
    detector = _detector()
    detector.reset(_reading(0.0))
    for k in range(1, 20):
        assert not detector.step(_reading(k * DT, load=0.1 * WEIGHT_N)).fell  # < 0.2 s: a hop
    assert not detector.step(_reading(20 * DT)).fell  # loaded again: the window restarts
    times = []
    for k in range(21, 200):
        if detector.step(_reading(k * DT, load=0.1 * WEIGHT_N)).fell:
            times.append(k * DT)
            break
    assert detector.verdict.fell and "10 % of the weight" in detector.verdict.reason
    assert times[0] == pytest.approx(21 * DT + 0.2, abs=1.5 * DT)


def test_a_joint_held_at_its_torque_limit_is_a_divergence():
    detector = _detector()
    detector.reset(_reading(0.0))
    for k in range(1, 40):  # 0.2 s at the limit, then it lets go
        assert not detector.step(_reading(k * DT, tau=(0.0, -50.0))).fell
    assert not detector.step(_reading(40 * DT, tau=(0.0, -20.0))).fell
    for k in range(41, 200):
        if detector.step(_reading(k * DT, tau=(99.95, 0.0))).fell:
            break
    assert detector.verdict.reason == "joint A stayed at its torque limit"
    assert detector.verdict.time_s == pytest.approx(41 * DT + 0.25, abs=1.5 * DT)
