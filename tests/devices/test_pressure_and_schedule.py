import math

import pytest
from pydantic import ValidationError

from exobench.devices.pressure import PressureDynamics
from exobench.devices.schedule import SwitchSchedule, parse_schedule
from exobench.errors import ConfigError, InvalidParameterError


def test_pressure_follows_the_first_order_response():
    dynamics = PressureDynamics(5e5, 3e5, fill_time_constant_s=0.4, vent_time_constant_s=0.6)
    dt = 0.001
    for step in range(1, 2001):
        dynamics.step(True, dt)
        if step in (100, 400, 1200, 2000):
            t = step * dt
            assert dynamics.pressure_Pa == pytest.approx(3e5 * (1 - math.exp(-t / 0.4)), rel=1e-9)
    top = dynamics.pressure_Pa
    for _ in range(1000):
        dynamics.step(False, dt)
    assert dynamics.pressure_Pa == pytest.approx(top * math.exp(-1.0 / 0.6), rel=1e-9)


def test_pressure_does_not_depend_on_the_step_and_is_capped_by_the_supply():
    fine = PressureDynamics(2e5, 3e5, 0.4, 0.6)
    coarse = PressureDynamics(2e5, 3e5, 0.4, 0.6)
    for _ in range(1000):
        fine.step(True, 0.001)
    for _ in range(10):
        coarse.step(True, 0.1)
    assert fine.pressure_Pa == pytest.approx(coarse.pressure_Pa, rel=1e-12)
    assert fine.pressure_Pa < 2e5


def test_negative_pressure_is_refused():
    with pytest.raises(InvalidParameterError):
        PressureDynamics(5e5, -1.0, 0.4, 0.6)


def test_schedule_parses_and_switches():
    schedule = parse_schedule("on=2,off=8,on=12")
    assert [schedule.is_on(t) for t in (0.0, 1.99, 2.0, 7.9, 8.0, 11.0, 12.5)] == [
        False,
        False,
        True,
        True,
        False,
        False,
        True,
    ]
    assert schedule.first(True) == 2.0 and schedule.first(False) == 8.0


@pytest.mark.parametrize("text", ["on=8,off=2", "on=2,on=2", "up=3", "on=x", "on=-1"])
def test_bad_schedules_are_refused(text):
    with pytest.raises(ConfigError):
        parse_schedule(text)


def test_schedule_in_a_config_must_be_in_order():
    with pytest.raises(ValidationError, match="increasing"):
        SwitchSchedule.model_validate(
            {"events": [{"time_s": 3, "active": True}, {"time_s": 1, "active": False}]}
        )
