"""Issue 15 item 4 inside the evaluation: how hard the device pushes the robot in step 1, from
the robot's sensors, against the device's logged strap and cuff forces."""

import json

import numpy as np
import pytest

from exobench.devices.config import PassiveElasticConfig
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.device_contacts import estimate_device_contacts
from exobench.evaluation.evaluate import run_evaluation
from exobench.experiments.hold import hold_scenario
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.scenario import run_scenario
from exobench.io.timeseries import read_timeseries_csv
from exobench.sim.config import SimConfig


@pytest.mark.slow
def test_the_devices_forces_in_step_1_are_measured_and_nothing_else_is_found(tmp_path):
    config = EvaluationConfig(
        duration_s=9.0,
        conditions=(ConditionConfig(name="4kg", load_kg=4.0),),
        render=False,
        device_contacts=True,
        device_contacts_search=True,
    )
    out = tmp_path / "evaluation"
    run_evaluation(config, out, show_progress=False, workers=1, report=False)
    figures = json.loads((out / "conditions" / "4kg" / "device_contacts.json").read_text())
    summary = json.loads((out / "summary.json").read_text())
    assert summary["4kg"]["device_contacts"] == figures
    assert figures["attachments"] == ["WAIST_R_S", "R_HIP_Y_S", "L_HIP_Y_S"]
    # Measured on the demo's 20 s condition: 0.26-0.29 % off at the median, 1.0-1.4 % at the
    # 95th percentile; the bound is 10 %.
    for contact in figures["contacts"]:
        assert contact["supported_hold_s"] > 3.0, contact
        assert contact["supported_force_error_share"] <= 0.1, contact
        assert contact["force_peak_N"] > 100.0, contact
    # Nothing but the device touches the robot: no contact is left over.
    assert figures["longest_unexpected_contact_s"] <= 0.01
    # Declared, every force is seen all through the lift; the cuffs' points searched instead,
    # one direction is blind at every reading (a vertical force between trunk and thighs).
    seen = figures["observability"]
    assert seen["declared"]["observable_share"] == 1.0
    assert seen["points_searched"]["observable_share"] == 0.0
    (blind,) = seen["points_searched"]["unobservable"]
    assert blind["WAIST_R_S Fz"] > 0.5 and blind["L_HIP_Y_S Fz"] < -0.2
    # The links found by the search as well (the declaration deciding what the residual
    # cannot tell, `assign_attachments`): measured 100 % of the supported hold, 0.4-0.5 % off.
    for contact in figures["contacts"]:
        assert contact["searched_link_accuracy"] >= 0.9, contact
        assert contact["searched_force_error_share"] <= 0.1, contact
    assert figures["searched_other_contact_s"] <= 0.01
    columns, table = read_timeseries_csv(out / "conditions" / "4kg" / "device_contacts.csv")
    assert columns[0] == "time_s" and "WAIST_R_S_true_fz_N" in columns
    assert "R_HIP_Y_S_searched_found" in columns and "searched_other_contact" in columns
    # A searched force is NaN only where the search has no contact on its link.
    for link in figures["attachments"]:
        found = table[:, columns.index(f"{link}_searched_found")] > 0.5
        searched = table[:, columns.index(f"{link}_searched_fx_N")]
        assert np.all(np.isfinite(searched[found])) and np.all(np.isnan(searched[~found]))
    fitted = [i for i, c in enumerate(columns) if "searched" not in c]
    assert np.all(np.isfinite(table[:, fitted]))


def test_a_device_that_touches_nowhere_is_skipped_with_the_reason():
    scenario = hold_scenario(
        HoldConfig(duration_s=0.1, device=PassiveElasticConfig(), snapshot=False)
    )
    run = run_scenario(scenario, show_progress=False)
    figures = estimate_device_contacts(scenario.robot, scenario.sim, run, run)
    assert "no contacts" in figures["skipped"]


def test_the_estimate_is_refused_for_a_robot_on_a_stand():
    with pytest.raises(ValueError, match="standing on its soles"):
        EvaluationConfig(device_contacts=True, sim=SimConfig(fixed_base=True))


def test_the_search_is_refused_without_the_device_contacts(tmp_path, capsys):
    from exobench.cli import main

    with pytest.raises(ValueError, match="device_contacts_search needs device_contacts"):
        EvaluationConfig(device_contacts_search=True)
    config = tmp_path / "bad.yaml"
    config.write_text("device_contacts_search: true\n", encoding="utf-8")
    out = tmp_path / "run"
    assert main(["evaluate", str(config), "--out", str(out)]) == 2
    said = capsys.readouterr().err.strip().splitlines()
    assert len(said) == 1 and "device_contacts" in said[0]
    assert not out.exists()
