"""Every device fault ends in a verdict naming it, a figure showing it, and no fall."""

import json

import numpy as np
import pytest

from exobench.devices.config import PneumaticLumbarConfig
from exobench.devices.faults import LeakFault, MuscleFailedFault, StrapSlipFault, ValveStuckFault
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from exobench.io.timeseries import read_timeseries_csv
from exobench.robot.model import load_robot_model

FAULTS = {
    "valve-stuck-closed": ValveStuckFault(start_s=3.0, open=False),
    "valve-stuck-open": ValveStuckFault(start_s=6.0, open=True),
    "leak": LeakFault(start_s=3.0, time_constant_s=1.0),
    "muscle-failed": MuscleFailedFault(start_s=3.0, side="left"),
    "strap-slip": StrapSlipFault(start_s=3.0, strap="cuff_right", remaining_share=0.05),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(FAULTS))
def test_a_fault_is_named_shown_and_survived(tmp_path, name):
    fault = FAULTS[name]
    schedule = SwitchSchedule(
        events=(SwitchEvent(time_s=2.0, active=True), SwitchEvent(time_s=7.0, active=False))
    )
    device = PneumaticLumbarConfig(target_pressure_MPa=0.3, schedule=schedule, faults=(fault,))
    config = EvaluationConfig(
        device=device,
        conditions=(ConditionConfig(name="4kg", load_kg=4.0),),
        duration_s=9.0,
        render=False,
    )
    out = tmp_path / "run"
    run_evaluation(config, out, show_progress=False)
    summary = json.loads((out / "summary.json").read_text())["4kg"]
    assert summary["verdict"].startswith(f"fault: {fault.describe()}")
    assert summary["faults"] == [fault.describe()]
    assert summary["step1_fall"] is None and summary["step2_fall"] is None
    # No joint at its torque limit in either step (the servos clip there).
    limits = load_robot_model().joint_effort_limits()
    for table in ("with_device.csv", "without_device.csv"):
        columns, values = read_timeseries_csv(out / "conditions" / "4kg" / table)
        torques = values[:, [i for i, c in enumerate(columns) if c.startswith("jointTorques_")]]
        assert np.all(np.abs(torques) < 0.999 * limits), table
    assert (out / "conditions" / "4kg" / "device_state.csv").is_file()
    assert (out / "figures" / "device_4kg.png").is_file()
    assert fault.describe() in (out / "report.html").read_text()
