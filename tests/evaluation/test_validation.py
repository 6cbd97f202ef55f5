"""`exobench validate`: the evaluation under a matrix of sensing conditions, errors vs the truth."""

import json
import math

import pytest
from pydantic import ValidationError

from exobench.cli import main
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.validation import SensingCase, ValidationConfig, default_cases
from exobench.evaluation.validation_report import validation_summary
from exobench.io.timeseries import read_timeseries_csv
from exobench.sim.config import JointDynamics, JointDynamicsConfig, SimConfig


def test_random_cases_run_once_per_seed_and_the_ideal_one_once():
    config = ValidationConfig()
    runs = config.runs()
    # ideal and friction draw nothing: once each.
    assert len(runs) == 2 + 3 * 5
    assert runs[0][0] == "ideal-seed1"
    assert [r[0] for r in runs if r[1].name == "hrp4-like"] == [
        f"hrp4-like-seed{k}" for k in range(1, 6)
    ]
    assert [c.name for c in default_cases()][-1] == "hrp4-like"


def test_case_names_must_be_unique_and_folder_names():
    with pytest.raises(ValidationError, match="given twice: a"):
        ValidationConfig(cases=(SensingCase(name="a"), SensingCase(name="a")))
    with pytest.raises(ValidationError):
        SensingCase(name="../up")


def test_a_case_changes_the_sensing_and_nothing_else():
    base = EvaluationConfig(
        sim=SimConfig(
            joints=JointDynamicsConfig(joints={"WAIST_P": JointDynamics(armature_kgm2=0.2)})
        )
    )
    case = SensingCase(
        name="x",
        joint_torque_noise_Nm=1.0,
        friction_Nm=0.7,
        mass_error_rel=0.1,
        torque_bias_Nm=0.2,
        torque_quantization_Nm=0.05,
    )
    got = case.evaluation(base, seed=4)
    assert got.sim.joints.default.frictionloss_Nm == 0.7
    waist = got.sim.joints.joints["WAIST_P"]
    assert (waist.frictionloss_Nm, waist.armature_kgm2) == (0.7, 0.2)
    assert (got.sim.noise.seed, got.sim.noise.joint_torque_Nm) == (4, 1.0)
    assert got.robot.model_error.mass_rel == 0.1 and got.robot.model_error.seed == 4
    assert got.sim.torque_sensing.bias_Nm == 0.2
    assert got.render is False
    assert got.conditions == base.conditions and got.device == base.device
    assert not SensingCase(name="f", friction_Nm=1.0).random


def _row(case, run, joint, rms, peak, verdict="ok"):
    return {
        "run": run,
        "case": case,
        "seed": 1,
        "condition": "4kg",
        "joint": joint,
        "verdict": verdict,
        "truth_rms_error_pct": rms,
        "truth_peak_error_pct": peak,
        "replay_max_error_deg": 0.1,
    }


def test_a_case_passes_only_within_its_bounds_and_with_every_verdict_ok():
    config = ValidationConfig(
        cases=(
            SensingCase(name="good", rms_error_max_pct=3.0, peak_error_max_pct=5.0),
            SensingCase(name="peaky", rms_error_max_pct=3.0, peak_error_max_pct=5.0),
            SensingCase(name="fell", rms_error_max_pct=3.0, peak_error_max_pct=5.0),
        )
    )
    rows = [
        _row("good", "good-1", "waist", 1.0, 2.0),
        _row("good", "good-2", "waist", 2.0, 4.0),
        _row("peaky", "peaky-1", "waist", 1.0, 6.0),
        _row("fell", "fell-1", "waist", math.nan, math.nan, verdict="step 2: robot fell"),
    ]
    summary = validation_summary(config, rows)
    good = summary["cases"]["good"]
    assert good["verdict"] == "ok"
    assert good["joints"]["waist"]["rms_error_pct"]["mean"] == pytest.approx(1.5)
    assert good["joints"]["waist"]["rms_error_pct"]["max"] == pytest.approx(2.0)
    assert "peak error 6.00 % > 5 %" in summary["cases"]["peaky"]["verdict"]
    assert "robot fell" in summary["cases"]["fell"]["verdict"]
    assert summary["verdict"] == "failed"


@pytest.mark.parametrize("args", [["--seeds", "0"], ["--workers", "0"]])
def test_bad_counts_are_one_line_and_nothing_written(tmp_path, capsys, args):
    out = tmp_path / "v"
    assert main(["validate", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("exobench: error: ")
    assert not out.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_validate_end_to_end_in_workers_as_in_one_process(tmp_path, capsys):
    config = ValidationConfig(
        evaluation=EvaluationConfig(
            conditions=(ConditionConfig(name="4kg", load_kg=4.0),), duration_s=8.0
        ),
        cases=(
            SensingCase(name="ideal", rms_error_max_pct=50.0, peak_error_max_pct=50.0),
            SensingCase(
                name="hrp4-like",
                joint_torque_noise_Nm=1.0,
                friction_Nm=1.0,
                mass_error_rel=0.1,
                rms_error_max_pct=50.0,
                peak_error_max_pct=50.0,
            ),
        ),
        seeds=1,
    )
    path = tmp_path / "matrix.yaml"
    path.write_text(json.dumps(config.model_dump(mode="json")))
    tables = {}
    for workers in ("2", "1"):
        out = tmp_path / f"w{workers}"
        assert (
            main(["validate", "--config", str(path), "--workers", workers, "--out", str(out)]) == 0
        )
        for name in ("config.yaml", "errors.csv", "summary.json", "validation.png"):
            assert (out / name).is_file()
        assert sorted(p.name for p in (out / "runs").iterdir()) == [
            "hrp4-like-seed1",
            "ideal-seed1",
        ]
        assert (out / "runs" / "ideal-seed1" / "conditions" / "4kg" / "assist.csv").is_file()
        tables[workers] = (out / "errors.csv").read_text()
        summary = json.loads((out / "summary.json").read_text())
        assert summary["verdict"] == "ok"
        assert summary["cases"]["hrp4-like"]["runs"] == 1
    # Parallel runs give the sequential run's numbers; the sensing changes them.
    assert tables["1"] == tables["2"]
    lines = tables["1"].strip().splitlines()
    assert len(lines) == 1 + 2 * 3
    ideal = [line.split(",") for line in lines[1:4]]
    hrp4 = [line.split(",") for line in lines[4:]]
    assert ideal[0][4] == "waist" and ideal[0][6] != hrp4[0][6]
    # Each run is an ordinary evaluation run directory.
    columns, _ = read_timeseries_csv(
        tmp_path / "w1" / "runs" / "ideal-seed1" / "conditions" / "4kg" / "assist.csv"
    )
    assert "assist_WAIST_P_Nm" in columns
    assert "waist RMS error" in capsys.readouterr().out
