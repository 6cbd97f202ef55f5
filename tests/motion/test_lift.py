"""The built-in lift against Pinocchio's kinematics, computed here independently."""

import numpy as np
import pinocchio as pin
import pytest

from exobench.motion.lift import LiftMotionConfig, lift_trajectory, solve_lift
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.inertial_error import InertialErrorConfig, with_inertial_errors
from exobench.robot.model import load_robot_model
from exobench.robot.robot_config import wrist_loads


@pytest.fixture(scope="module")
def lift():
    robot = load_robot_model(point_masses=wrist_loads(2.0))
    return robot, lift_trajectory(robot, LiftMotionConfig())


def test_lift_starts_bent_rises_holds_and_lowers(lift):
    _, trajectory = lift
    assert [p[0] for p in trajectory.phases] == ["lift", "hold", "lower"]
    assert np.all(np.diff(trajectory.times_s) <= 0.01 + 1e-12)  # ≥ 100 Hz
    waist = trajectory.columns(("WAIST_P",))[:, 0]
    assert 50 <= np.degrees(waist[0]) <= 60 and abs(waist[400]) < 0.02
    assert waist[-1] == pytest.approx(waist[0])
    knee = trajectory.columns(("R_KNEE",))[:, 0]
    hip = trajectory.columns(("R_HIP_P",))[:, 0]
    assert knee[0] > knee[400] > 0.0 and hip[0] < hip[400] < 0.0  # flexed at the start


def test_feet_stay_put_and_the_com_stays_over_the_support(lift):
    robot, trajectory = lift
    model, data = robot.pinocchio, robot.create_data()
    lower, upper = robot.joint_position_limits()
    # Within the QP solver's tolerance.
    assert np.all(trajectory.positions_rad >= lower - 1e-6)
    assert np.all(trajectory.positions_rad <= upper + 1e-6)
    first = None
    for k in range(0, 401, 25):
        q = configuration_with_foot_fixed(
            robot, trajectory.positions_rad[k], "right_sole", pin.SE3.Identity()
        )
        pin.framesForwardKinematics(model, data, q)
        left = data.oMf[model.getFrameId("left_sole")]
        if first is None:
            first = left.copy()
        # With the right sole fixed, the left one does not move either and stays flat.
        np.testing.assert_allclose(left.translation, first.translation, atol=1e-3)
        np.testing.assert_allclose(left.rotation, np.eye(3), atol=2e-3)
        com = pin.centerOfMass(model, data, q)
        half_x = robot.soles["right"].half_extents_m[0]
        centre_x = (
            data.oMf[model.getFrameId("right_sole")].translation[0] + left.translation[0]
        ) / 2
        assert abs(com[0] - centre_x) < half_x - 0.02
        assert min(left.translation[1], 0.0) < com[1] < max(left.translation[1], 0.0)


def test_lift_is_cached_as_a_trajectory_file(lift, tmp_path, monkeypatch):
    robot, trajectory = lift
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path))
    again = lift_trajectory(robot)
    files = list((tmp_path / "motions").glob("lift-*.csv"))
    assert len(files) == 1
    np.testing.assert_allclose(again.positions_rad, trajectory.positions_rad, atol=1e-7)
    cached = lift_trajectory(robot)
    assert cached.phases == again.phases
    # The run that solved the lift (cold cache) gets exactly what later runs read back.
    np.testing.assert_array_equal(cached.positions_rad, again.positions_rad)
    np.testing.assert_array_equal(cached.times_s, again.times_s)


def test_a_model_with_other_inertias_gets_its_own_lift(jvrc, tmp_path, monkeypatch):
    # The controller's believed model (robot.model_error) shares the URDF: keyed on the URDF
    # alone, it was handed the lift solved for another model, which did not start where its
    # own bent posture is (a 0.46° step of the hips' command at t = 0, the waist saturated).
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path))
    loads = wrist_loads(2.0)
    believed = with_inertial_errors(jvrc, InertialErrorConfig(mass_rel=0.1, seed=4))
    config = LiftMotionConfig()
    for robot in (jvrc.with_point_masses(loads), believed.with_point_masses(loads)):
        cached = lift_trajectory(robot, config)
        np.testing.assert_allclose(
            cached.positions_rad, solve_lift(robot, config).positions_rad, atol=1e-7
        )
    assert len(list((tmp_path / "motions").glob("lift-*.csv"))) == 2
