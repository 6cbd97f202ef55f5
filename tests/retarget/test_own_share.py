"""The person's own share of the lumbar moment, and what it does to the vector field's curve."""

import numpy as np
import pytest

from exobench.errors import ConfigError
from exobench.io.timeseries import write_timeseries_csv
from exobench.motion.recorded_motion import RecordedMotionError, own_share_along
from exobench.motion.trajectory import JointTrajectory
from exobench.retarget.own_share import own_share_profile, write_own_share


def test_the_share_is_the_ratio_where_the_moment_is_large_and_one_elsewhere():
    needed = np.array([2.0, 50.0, 150.0, 100.0, -60.0, 10.0])
    own = np.array([0.0, 10.0, 3.0, 120.0, 30.0, 0.0])
    # 15 % of the 150 N·m peak is 22.5 N·m: the first and last are small; 120/100 clips to 1;
    # an own torque against the moment needed clips to 0.
    np.testing.assert_allclose(own_share_profile(needed, own), [1.0, 0.2, 0.02, 1.0, 0.0, 1.0])


def test_the_table_is_put_on_the_robots_slower_time(tmp_path):
    trial = tmp_path / "trial.csv"
    t = np.arange(5) * 0.01 + 3.0
    write_timeseries_csv(
        trial, ["time_s", "tauDyn_Nm", "tauJoint_Nm"], np.column_stack([t, 100 * np.ones(5), t])
    )
    share = write_own_share(tmp_path / "share.csv", trial, time_scale=2.0)
    written = np.loadtxt(tmp_path / "share.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(written[:, 0], [0.0, 0.02, 0.04, 0.06, 0.08])
    np.testing.assert_allclose(written[:, 1], share)


def test_along_a_sequence_the_hold_is_filled_in(tmp_path):
    table = tmp_path / "share.csv"
    write_timeseries_csv(table, ["time_s", "own_share"], np.array([[0.0, 0.0], [1.0, 1.0]]))
    trajectory = JointTrajectory(np.linspace(0, 1, 11), ("A",), np.zeros((11, 1)))
    frames = np.array([10.0, 5.0, np.nan, np.nan, np.nan, 0.0])
    np.testing.assert_allclose(
        own_share_along(trajectory, frames, table), [1.0, 0.5, 0.375, 0.25, 0.125, 0.0]
    )
    (tmp_path / "bad.csv").write_text("time_s,share\n0,1\n")
    with pytest.raises(RecordedMotionError, match="no time_s and own_share"):
        own_share_along(trajectory, frames, tmp_path / "bad.csv")


def test_the_share_cannot_be_given_twice(jvrc, tmp_path):
    from exobench.experiments.lift_config import LiftRunConfig
    from exobench.experiments.lift_setup import LiftSetup
    from tests.motion.test_recorded_motion import person_like_trial

    trajectory = tmp_path / "trajectory.csv"
    person_like_trial(jvrc).save(trajectory)
    share = tmp_path / "share.csv"
    write_timeseries_csv(share, ["time_s", "own_share"], np.array([[0.0, 0.5], [100.0, 0.5]]))
    config = LiftRunConfig.model_validate(
        {
            "controller": {"type": "vector-field", "own_share": 0.3},
            "motion": {"trajectory": str(trajectory), "own_share": str(share)},
        }
    )
    with pytest.raises(ConfigError, match="given twice"):
        LiftSetup(jvrc, config)
    # With the share on the motion alone, the field's curve is the device's part of f(x).
    alone = config.model_copy(update={"controller": type(config.controller)()})
    setup = LiftSetup(jvrc, alone)
    assert setup.field is not None
    np.testing.assert_allclose(setup.field.curve_Nm, 0.5 * setup.reference.values[:, 0])
    # The torque tracker has no use for it: refused, not ignored.
    tracked = LiftRunConfig.model_validate(
        config.model_dump(mode="json") | {"controller": {"type": "torque-tracking"}}
    )
    with pytest.raises(ConfigError, match="vector-field tracker"):
        LiftSetup(jvrc, tracked)
