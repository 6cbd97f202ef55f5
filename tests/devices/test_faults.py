"""Device faults injected by config: each changes the device's truth the way it should."""

import math

import numpy as np
import pytest

from exobench.devices.config import PneumaticLumbarConfig
from exobench.devices.faults import LeakFault, MuscleFailedFault, StrapSlipFault, ValveStuckFault
from exobench.devices.pressure import PressureDynamics
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.experiments.hold import hold_scenario
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.scenario import run_scenario

ON_AT_0_5 = SwitchSchedule(events=(SwitchEvent(time_s=0.5, active=True),))


def test_a_leak_lowers_the_settled_pressure_exactly():
    tau, leak, target = 0.4, 2.0, 3e5
    dynamics = PressureDynamics(5e5, target, tau, 0.6)
    dt = 0.001
    for step in range(1, 3001):
        dynamics.step(True, dt, leak)
        if step in (200, 3000):
            t = step * dt
            rate = 1 / tau + 1 / leak
            settled = target / tau / rate
            assert dynamics.pressure_Pa == pytest.approx(settled * (1 - math.exp(-rate * t)))
    assert dynamics.pressure_Pa == pytest.approx(target * leak / (leak + tau), rel=1e-3)


def _device_truth(faults, duration_s=2.0):
    device = PneumaticLumbarConfig(target_pressure_MPa=0.3, schedule=ON_AT_0_5, faults=faults)
    config = HoldConfig(duration_s=duration_s, device=device, snapshot=False)
    scenario = hold_scenario(config)
    run = run_scenario(scenario, show_progress=False)
    assert not run.fall().fell and not run.truth_fall().fell
    columns = list(run.device_columns)
    truth = run.device_truth
    return {name: truth[:, columns.index(name)] for name in columns}, truth[:, 0]


@pytest.fixture(scope="module")
def healthy():
    return _device_truth(())


def test_a_valve_stuck_closed_never_fills_and_one_stuck_open_ignores_the_schedule():
    closed, t = _device_truth((ValveStuckFault(start_s=0.0, open=False),))
    assert np.all(closed["valve_open"] == 0.0) and np.all(closed["pressure_MPa"] == 0.0)
    opened, t = _device_truth((ValveStuckFault(start_s=0.2, open=True),))
    assert np.all(opened["valve_open"][t >= 0.2] == 1.0)
    assert np.all(opened["valve_open"][t < 0.2] == 0.0)


def test_one_muscle_failed_pulls_nothing_while_the_other_does(healthy):
    failed, t = _device_truth((MuscleFailedFault(start_s=1.0, side="left"),))
    late = t > 1.0
    assert np.all(failed["muscle_left_force_N"][late] == 0.0)
    assert np.all(failed["muscle_right_force_N"][late] > 100.0)
    before = (t > 0.8) & (t < 1.0)
    np.testing.assert_allclose(
        failed["muscle_left_force_N"][before], healthy[0]["muscle_left_force_N"][before]
    )


def test_a_leak_keeps_the_pressure_below_the_regulated_one(healthy):
    leaking, t = _device_truth((LeakFault(start_s=0.0, time_constant_s=1.0),))
    end = t > 1.8
    assert leaking["pressure_MPa"][end].max() < 0.8 * healthy[0]["pressure_MPa"][end].min()


def test_a_slipping_cuff_lets_its_arm_swing_away_and_its_side_assist_less(healthy):
    fault = StrapSlipFault(start_s=1.0, strap="cuff_right", remaining_share=0.1)
    slipping, t = _device_truth((fault,))
    good = healthy[0]
    end, before = t > 1.5, t < 1.0
    # The cuff's force is set by the arm's balance, not its stiffness: it holds on, but slides.
    swing = (
        good["hinge_right_angle_rad"][end].mean() - slipping["hinge_right_angle_rad"][end].mean()
    )
    assert swing > 0.15
    torque = "hinge_right_extension_torque_Nm"
    assert slipping[torque][end].mean() < 0.85 * good[torque][end].mean()
    other = "hinge_left_extension_torque_Nm"
    assert slipping[other][end].mean() == pytest.approx(good[other][end].mean(), rel=0.15)
    np.testing.assert_allclose(slipping[torque][before], good[torque][before])
