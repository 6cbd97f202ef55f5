"""Each run of an evaluation sees its own sensor noise: it does not cancel in the subtraction."""

import numpy as np
import pytest
from scipy.signal import butter, filtfilt

from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from exobench.io.timeseries import read_timeseries_csv
from exobench.sim.config import NoiseConfig, SimConfig
from exobench.sim.sensor_noise import SensorNoise

SIGMA_NM = 1.0


def test_streams_of_one_seed_differ_and_repeat():
    config = NoiseConfig(seed=5, joint_torque_Nm=1.0)
    draws = {k: SensorNoise(config, k).rng.normal(size=4) for k in [(0, 1), (0, 2, 1), (1, 1)]}
    again = SensorNoise(config, (0, 1)).rng.normal(size=4)
    np.testing.assert_array_equal(draws[(0, 1)], again)
    assert not np.allclose(draws[(0, 1)], draws[(0, 2, 1)])
    assert not np.allclose(draws[(0, 1)], draws[(1, 1)])


def _high_frequency_spread(tmp_path, name, noise):
    config = EvaluationConfig(
        duration_s=6.0,
        conditions=(ConditionConfig(name="4kg", load_kg=4.0),),
        sim=SimConfig(noise=noise),
        render=False,
    )
    run_evaluation(config, tmp_path / name, show_progress=False)
    columns, values = read_timeseries_csv(tmp_path / name / "conditions" / "4kg" / "assist.csv")
    assist = values[:, columns.index("assist_WAIST_P_Nm")]
    # What is above 5 Hz: the motion has almost nothing there, white noise 95 % of its power.
    b, a = butter(4, 5.0 / 100.0)
    return float(np.std(assist - filtfilt(b, a, assist)))


@pytest.mark.slow
def test_torque_noise_spreads_the_assist_by_root_two_sigma(tmp_path):
    clean = _high_frequency_spread(tmp_path, "clean", NoiseConfig())
    noisy = _high_frequency_spread(tmp_path, "noisy", NoiseConfig(seed=3, joint_torque_Nm=SIGMA_NM))
    # Step 1's and step 2's noise are independent, so their difference spreads by √2 σ. (With
    # one noise sample for both steps it cancelled: the spread stayed the clean one.)
    spread = np.sqrt(max(noisy**2 - clean**2, 0.0))
    assert spread == pytest.approx(np.sqrt(2.0) * SIGMA_NM * np.sqrt(0.95), rel=0.15)


@pytest.mark.slow
def test_same_config_same_bytes_from_a_cold_cache_other_seed_other_noise(tmp_path, monkeypatch):
    # The first evaluation solves the lift into an empty cache, the second reads it back.
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path / "cache"))

    def tables(name, seed):
        config = EvaluationConfig(
            duration_s=3.0,
            conditions=(ConditionConfig(name="4kg", load_kg=4.0),),
            sim=SimConfig(noise=NoiseConfig(seed=seed, joint_torque_Nm=0.5, encoder_rad=1e-4)),
            render=False,
        )
        run_evaluation(config, tmp_path / name, show_progress=False)
        folder = tmp_path / name / "conditions" / "4kg"
        return {f.name: f.read_bytes() for f in sorted(folder.glob("*.csv"))}

    cold = tables("cold", 1)
    assert (tmp_path / "cache" / "motions").is_dir()
    warm = tables("warm", 1)
    other = tables("other", 2)
    assert cold.keys() == warm.keys() and "assist.csv" in cold
    for name in cold:
        assert cold[name] == warm[name], name
    assert other["with_device.csv"] != cold["with_device.csv"]
    assert other["assist.csv"] != cold["assist.csv"]


@pytest.mark.slow
def test_conditions_in_parallel_processes_give_the_sequential_tables(tmp_path):
    # Issue 16: the conditions are independent experiments; two processes give the same bytes.
    config = EvaluationConfig(
        duration_s=3.0,
        conditions=(
            ConditionConfig(name="4kg", load_kg=4.0),
            ConditionConfig(name="6kg", load_kg=6.0),
        ),
        sim=SimConfig(noise=NoiseConfig(seed=4, joint_torque_Nm=0.5)),
        render=False,
    )
    sequential = run_evaluation(config, tmp_path / "one", show_progress=False, workers=1)
    parallel = run_evaluation(config, tmp_path / "two", show_progress=False, workers=2)
    for name in ("4kg", "6kg"):
        one, two = (tmp_path / run / "conditions" / name for run in ("one", "two"))
        files = sorted(f.name for f in one.glob("*.csv"))
        assert files and files == sorted(f.name for f in two.glob("*.csv"))
        for file in files:
            assert (one / file).read_bytes() == (two / file).read_bytes(), (name, file)
        assert sequential.conditions[name].verdict == parallel.conditions[name].verdict
