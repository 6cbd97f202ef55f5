"""Per-phase and whole-motion statistics of step 3, and the verdicts, on tables of known answer."""

import numpy as np
import pytest

from exobench.evaluation.condition_facts import ConditionFacts
from exobench.evaluation.metrics import ConditionTables, condition_metrics, joint_statistics

PERIOD = 0.005


def _tables(robot, assist_by_joint, truth_by_joint, x, with_device_torque=1.0):
    """Tables of a condition whose assist and truth are constant per joint."""
    n = x.size
    t = np.arange(n) * PERIOD
    names = robot.joint_names
    columns = ["time_s", *(f"jointAngles_{j}_rad" for j in names)]
    columns += [f"jointTorques_{j}_Nm" for j in names]
    assist = np.column_stack([t, *(np.full(n, assist_by_joint.get(j, 0.0)) for j in names)])
    truth = np.column_stack([t, *(np.full(n, truth_by_joint.get(j, 0.0)) for j in names)])
    with_device = np.column_stack([t, np.zeros((n, len(names))), np.full((n, len(names)), 1.0)])
    with_device[:, 1 + len(names) :] = with_device_torque
    without = with_device.copy()
    without[:, 1 + len(names) :] += assist[:, 1:]
    controller = np.column_stack([t, x, np.zeros(n), np.zeros(n), np.zeros(n)])
    reference = np.zeros((2, 2))
    return ConditionTables(with_device, without, columns, assist, truth, controller, reference)


def _facts(**changes):
    facts = dict(
        step1_fall=None,
        step2_fall=None,
        mujoco_warnings=0,
        wall_time_s=1.0,
        simulated_s=2.0,
        lift_end_x=1 / 3,
        hold_end_x=2 / 3,
        waist_joint="WAIST_P",
        controller="vector-field",
        load_kg_per_wrist=2.0,
        target_pressure_MPa=None,
    )
    return ConditionFacts(**(facts | changes))


def _sequence():
    """x over 20 s: rest 3 s, lift 3–7 s, hold 7–12 s, lower 12–15 s, rest."""
    t = np.arange(0, 20, PERIOD)
    x = np.clip((t - 3) / 4 / 3, 0, 1 / 3)
    x = np.where(t > 7, np.clip(1 / 3 + (t - 7) / 5 / 3, 0, 2 / 3), x)
    return np.where(t > 12, np.clip(2 / 3 + (t - 12) / 3 / 3, 0, 1.0), x)


def test_joint_statistics_known_answers(jvrc):
    names = jvrc.joint_names
    # Three plateaus of 1 s each: the peaks' smoothing (`PEAK_LOWPASS_HZ`) keeps their values.
    n = 200
    x = np.zeros(3 * n)
    tables = _tables(jvrc, {}, {}, x)
    i = names.index("WAIST_P")
    tables.assist[:, 1 + i] = np.repeat([-10.0, -40.0, -20.0], n)
    tables.truth[:, 1 + i] = np.repeat([-11.0, -39.0, -20.0], n)
    tables.without_device[:, 1 + len(names) + i] = np.repeat([-9.0, -39.0, -19.0], n)
    stats = joint_statistics(tables, "WAIST_P", i, np.ones(3 * n, dtype=bool))
    assert stats.mean_Nm == pytest.approx(-70.0 / 3)
    assert stats.peak_Nm == pytest.approx(-40.0, abs=1e-9)
    assert stats.truth_peak_Nm == pytest.approx(-39.0, abs=1e-9)
    assert stats.truth_mean_Nm == pytest.approx(-70.0 / 3)
    rms = np.sqrt(2.0 / 3.0)
    assert stats.truth_rms_error_Nm == pytest.approx(rms)
    assert stats.truth_rms_error_pct == pytest.approx(100 * rms / 39.0)
    assert stats.truth_peak_error_pct == pytest.approx(100 / 39.0)
    # White noise on the assist moves its raw extreme by several σ, its smoothed peak hardly.
    noisy = tables.assist[:, 1 + i] + np.random.default_rng(0).normal(0.0, 1.0, 3 * n)
    tables.assist[:, 1 + i] = noisy
    rough = joint_statistics(tables, "WAIST_P", i, np.ones(3 * n, dtype=bool))
    assert abs(noisy.min() + 40.0) > 2.0
    assert rough.peak_Nm == pytest.approx(-40.0, abs=0.8)
    tables.assist[:, 1 + i] = np.repeat([-10.0, -40.0, -20.0], n)
    assert stats.with_device_mean_Nm == 1.0
    assert stats.without_device_mean_Nm == pytest.approx(-67.0 / 3)
    # A joint the device barely acts on has its error in N·m only.
    knee = names.index("R_KNEE")
    tables.assist[:, 1 + knee] = 0.3
    tables.truth[:, 1 + knee] = 0.5
    knee_stats = joint_statistics(tables, "R_KNEE", knee, np.ones(3 * n, dtype=bool))
    assert knee_stats.truth_rms_error_Nm == pytest.approx(0.2)
    assert knee_stats.truth_rms_error_pct is None and knee_stats.truth_peak_error_pct is None


def test_per_phase_statistics_of_a_lift_hold_lower(jvrc):
    x = _sequence()
    tables = _tables(jvrc, {"WAIST_P": -30.0, "R_HIP_P": 5.0}, {"WAIST_P": -32.0}, x)
    # The assist changes between the phases: -60 while lifting, -30 otherwise.
    t = tables.assist[:, 0]
    waist = 1 + jvrc.joint_names.index("WAIST_P")
    tables.assist[(t >= 3.0) & (t < 7.0), waist] = -60.0
    metrics = condition_metrics(jvrc, tables, _facts())
    assert metrics.verdict == "ok"
    assert set(metrics.phases_s) == {"lift", "hold", "lower"}
    assert metrics.phases_s["lift"][0] == pytest.approx(3.0, abs=0.1)
    assert metrics.phases_s["lower"][1] == pytest.approx(15.0, abs=0.1)
    per_phase = metrics.per_phase
    assert per_phase is not None and metrics.assist is not None
    assert per_phase["lift"]["waist"].mean_Nm == pytest.approx(-60.0, abs=1.0)
    assert per_phase["hold"]["waist"].mean_Nm == pytest.approx(-30.0, abs=0.5)
    assert per_phase["lower"]["waist"].truth_rms_error_Nm == pytest.approx(2.0)
    assert per_phase["hold"]["hip_right"].mean_Nm == pytest.approx(5.0)
    assert metrics.assist["waist"].peak_Nm == -60.0
    assert metrics.replay_difference_rms_deg == 0.0
    assert metrics.all_joints_peak_assist_Nm["WAIST_P"] == -60.0
    json_keys = set(metrics.as_json())
    assert {"per_phase", "replay_difference_rms_deg", "all_joints_peak_assist_Nm"} <= json_keys


@pytest.mark.parametrize(
    ("facts", "x", "assist", "expected"),
    [
        ({"step1_fall": "trunk low at t = 4.00 s"}, "lift", -30.0, "step 1: robot fell"),
        ({"step2_fall": "base tilted at t = 1.00 s"}, "lift", -30.0, "step 2: robot fell"),
        ({}, "none", -30.0, "did not lift the robot (x reached 0.000 of 0.333)"),
        ({}, "lift", np.nan, "not finite"),
    ],
)
def test_a_failed_condition_gets_a_verdict_and_no_numbers(jvrc, facts, x, assist, expected):
    path = _sequence() if x == "lift" else np.zeros(4000)
    tables = _tables(jvrc, {"WAIST_P": assist}, {"WAIST_P": -30.0}, path)
    metrics = condition_metrics(jvrc, tables, _facts(**facts))
    assert expected in metrics.verdict
    assert metrics.assist is None and metrics.per_phase is None
    assert set(metrics.as_json()) == {"phases_s", "verdict", "assist"}
