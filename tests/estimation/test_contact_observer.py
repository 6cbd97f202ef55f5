"""The contact observer on a standing JVRC-1 pulled at the left elbow, against the simulator's
truth: the base state from the IMU and the legs, the external force at the base and on every
joint row, and its detection."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_detector import ContactDetector, ContactDetectorConfig
from exobench.estimation.contact.momentum_observer import GeneralizedMomentumObserver
from tests.estimation.contact_scenarios import ELBOW_PULL, estimate, run_contact_scenario


@pytest.fixture(scope="module")
def elbow_pull():
    return run_contact_scenario((ELBOW_PULL,), 2.5)


@pytest.fixture(scope="module")
def estimates(elbow_pull):
    """The base state, the observer's residual and the base's external force at each reading."""
    return [(e.time_s, e.q, e.residual, e.force_N) for e in estimate(elbow_pull)]


def test_the_base_pose_follows_the_truth_from_the_imu_and_the_legs(elbow_pull, estimates):
    truth = elbow_pull.run.truth
    start = truth[0, 1:4]
    first_q = estimates[0][1]
    for time_s, q, _, _ in estimates[::20]:
        row = min(int(np.searchsorted(truth[:, 0], time_s)), truth.shape[0] - 1)
        # The world is set on the floor between the soles: compare displacements.
        moved, moved_truth = q[:3] - first_q[:3], truth[row, 1:4] - start
        assert np.linalg.norm(moved - moved_truth) < 2e-3
        quaternion = truth[row, [5, 6, 7, 4]]  # xyzw from wxyz
        turned = pin.Quaternion(q[3:7]).toRotationMatrix()
        true_turn = pin.Quaternion(quaternion).normalized().toRotationMatrix()
        assert np.linalg.norm(pin.log3(turned.T @ true_turn)) < 0.01  # [rad]


def test_the_base_rows_find_the_pull_and_its_strength(elbow_pull, estimates):
    for time_s, _, _, force in estimates:
        truth = elbow_pull.truth_at(time_s, [f"probe_f{a}_N" for a in "xyz"])
        if 1.0 < time_s < 1.8:  # the pull held, the observer settled (K = 50 /s)
            assert np.linalg.norm(force - truth) < 1.0
            assert np.linalg.norm(force) == pytest.approx(25.0, abs=1.0)
        elif time_s < 0.8 or time_s > 2.1:
            assert np.linalg.norm(force) < 1.5


def test_every_joint_row_is_the_pulls_generalized_force(elbow_pull, estimates):
    robot = elbow_pull.robot
    columns = [f"device_tau_{j}_Nm" for j in robot.joint_names]
    for time_s, _, residual, _ in estimates:
        if 1.0 < time_s < 1.8:
            truth = elbow_pull.truth_at(time_s, columns)
            assert np.max(np.abs(residual[6:] - truth)) < 0.3  # [N·m]; the pull gives up to 8
    shoulder = robot.joint_index("L_SHOULDER_R")
    assert max(abs(r[6 + shoulder]) for t, _, r, _ in estimates if 1.0 < t < 1.8) > 5.0


def test_the_detector_switches_once_on_and_once_off(estimates):
    detector = ContactDetector()
    states = [detector.step(t, force).in_contact for t, _, _, force in estimates]
    times = np.array([t for t, *_ in estimates])
    switches = np.flatnonzero(np.diff(np.array(states, dtype=int)))
    assert len(switches) == 2
    on, off = times[switches[0] + 1], times[switches[1] + 1]
    assert 0.8 < on < 0.9 and 1.8 < off < 2.0


def test_the_detector_holds_through_chatter_near_its_thresholds():
    detector = ContactDetector(ContactDetectorConfig(on_N=8.0, off_N=4.0, on_s=0.02, off_s=0.05))
    rng = np.random.default_rng(0)
    times = np.arange(0.0, 1.0, 0.005)
    # 6 ± 1.5 N: between the thresholds, it never switches on; then 10 N on; then 6 N stays on.
    forces = np.where(times < 0.4, 6.0, np.where(times < 0.6, 10.0, 6.0)) + rng.normal(
        0, 1.5, times.size
    )
    states = [
        detector.step(t, np.array([f, 0.0, 0.0])).in_contact
        for t, f in zip(times, forces, strict=True)
    ]
    assert not any(states[: int(0.4 / 0.005)])
    assert all(states[int(0.65 / 0.005) :])
    with pytest.raises(ValueError):
        ContactDetectorConfig(on_N=4.0, off_N=8.0)


def test_a_bad_gain_is_refused(jvrc):
    with pytest.raises(InvalidParameterError):
        GeneralizedMomentumObserver(jvrc, 0.0)
