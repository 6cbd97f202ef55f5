import math

import numpy as np
import pytest

from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.motion.path_table import PathTable

X = np.linspace(0.0, 1.0, 11)


def _table(value):
    return PathTable(("J",), X, np.full(11, value))


def test_constant_assist_gives_the_exact_first_order_response():
    # At rest, f = −50 N·m, motor τ = −20 N·m: the device carries −30 N·m.
    observer = AssistTorqueObserver(_table(-50.0), None, gain_per_s=20.0, period_s=0.005)
    observer.reset(0.0, -20.0, 0.0)
    for k in range(1, 101):
        estimate = observer.step(0.0, -20.0, 0.0)
        assert estimate == pytest.approx(-30.0 * (1 - math.exp(-20.0 * 0.005 * k)), rel=1e-12)


def test_offset_initialization_starts_at_the_reference():
    observer = AssistTorqueObserver(_table(-50.0), None, 20.0, 0.005, "offset")
    assert observer.reset(0.0, -20.0, 0.0) == -50.0
    assert observer.step(0.0, -20.0, 0.0) == pytest.approx(-50.0 + 20.0 * (1 - math.exp(-0.1)))


def test_momentum_term_removes_the_inertial_torque():
    # One joint with inertia m and no gravity (f = 0): m θ̈ = τ_j + τ_ast. The motor swings it
    # (τ_j sinusoidal) while the assist is a constant 12 N·m.
    m, dt, assist = 2.0, 0.005, 12.0
    with_momentum = AssistTorqueObserver(_table(0.0), _table(m), 30.0, dt)
    quasi_static = AssistTorqueObserver(_table(0.0), None, 30.0, dt)
    omega = 0.0
    with_momentum.reset(0.0, 0.0, omega)
    quasi_static.reset(0.0, 0.0, omega)
    errors, static_errors = [], []
    for k in range(2000):
        torque = 40.0 * math.sin(2.0 * math.pi * 1.5 * k * dt)
        # The torque is held over the period, as the observer assumes; integrate exactly.
        omega += (torque + assist) / m * dt
        estimate = with_momentum.step(0.0, torque, omega)
        static = quasi_static.step(0.0, torque, omega)
        if k > 400:
            errors.append(estimate - assist)
            static_errors.append(static - assist)
    assert np.abs(errors).max() < 0.05 * assist
    assert np.abs(static_errors).max() > 0.5 * assist


def test_bad_gains_are_refused():
    from exobench.errors import InvalidParameterError

    with pytest.raises(InvalidParameterError):
        AssistTorqueObserver(_table(0.0), None, 0.0, 0.005)
